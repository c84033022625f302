// Markdown tables: a pipe inside a cell is escaped (GFM 0.29, "Tables"), every row keeps the
// header's cell count, and the reader gives back what the writer was given.
#include "core/markdown_table.h"

#include <gtest/gtest.h>

#include <sstream>

#include "core/errors.h"

namespace maglev {
namespace {

TEST(MarkdownTable, EscapesPipesAndLineBreaksInACell) {
  EXPECT_EQ(markdown_cell("|S(0)|"), "\\|S(0)\\|");
  EXPECT_EQ(markdown_cell("max |e_x|"), "max \\|e_x\\|");
  EXPECT_EQ(markdown_cell("two\nlines"), "two lines");
  EXPECT_EQ(markdown_cell("plain"), "plain");
}

TEST(MarkdownTable, EveryLineHasTheHeadersCellCountAndReadsBack) {
  const std::vector<std::string> header{"axis", "|S(0)|", "max |e_x|"};
  MarkdownTable t(header);
  t.row({"x", "0.659", "a|b|c"}).row({"y", "", "|"});
  std::istringstream lines(t.text());
  std::vector<std::vector<std::string>> read;
  for (std::string line; std::getline(lines, line);) read.push_back(markdown_row_cells(line));
  ASSERT_EQ(read.size(), 4u);
  for (const auto& cells : read) EXPECT_EQ(cells.size(), header.size());
  EXPECT_EQ(read[0], header);
  EXPECT_EQ(read[1], (std::vector<std::string>{"---", "---", "---"}));
  EXPECT_EQ(read[2], (std::vector<std::string>{"x", "0.659", "a|b|c"}));
  EXPECT_EQ(read[3], (std::vector<std::string>{"y", "", "|"}));
}

TEST(MarkdownTable, RefusesARowWithAnotherCellCount) {
  MarkdownTable t({"a", "b"});
  EXPECT_THROW(t.row({"1"}), InvalidInput);
  EXPECT_THROW(t.row({"1", "2", "3"}), InvalidInput);
  EXPECT_EQ(t.rows(), 0u);
}

}  // namespace
}  // namespace maglev
