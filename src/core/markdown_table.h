#pragma once
/// @file Markdown tables (GitHub-flavoured, GFM) of the generated reports, report.md and
/// comparison.md: the one place that writes a table cell, so that a cell holding `|S(0)|` or
/// `max |e_x|` stays one cell and every row has the header's cell count.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace maglev {

/// `text` as one GFM table cell: `|` written `\|` (GFM 0.29, "Tables": a pipe inside a cell is
/// escaped), a line break written as a space (a row is one line).
std::string markdown_cell(std::string_view text);

/// The cells of one table line: split at the unescaped `|`, the outer pipes dropped, `\|` read
/// back as `|`, each cell trimmed of spaces. The reader of what MarkdownTable writes.
std::vector<std::string> markdown_row_cells(std::string_view line);

/// A table row by row: the header, the `|---|` separator and the rows, each cell through
/// markdown_cell.
class MarkdownTable {
 public:
  explicit MarkdownTable(std::vector<std::string> header);
  /// One row; InvalidInput when it has not the header's number of cells.
  MarkdownTable& row(std::vector<std::string> cells);
  std::size_t columns() const { return header_.size(); }
  std::size_t rows() const { return rows_.size(); }
  /// Header, separator and rows, one line each, every line ending in a newline.
  std::string text() const;

 private:
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

}  // namespace maglev
