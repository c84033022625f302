#include "core/markdown_table.h"

#include <utility>

#include "core/errors.h"

namespace maglev {

std::string markdown_cell(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    if (c == '|')
      out += "\\|";
    else if (c == '\n' || c == '\r')
      out += ' ';
    else
      out += c;
  }
  return out;
}

std::vector<std::string> markdown_row_cells(std::string_view line) {
  auto trim = [](std::string s) {
    const auto b = s.find_first_not_of(' ');
    if (b == std::string::npos) return std::string();
    return s.substr(b, s.find_last_not_of(' ') - b + 1);
  };
  std::vector<std::string> cells;
  std::string cell;
  bool opened = false;  // the leading pipe seen
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (c == '\\' && i + 1 < line.size() && line[i + 1] == '|') {
      cell += '|';
      ++i;
    } else if (c == '|') {
      if (opened) cells.push_back(trim(cell));
      opened = true;
      cell.clear();
    } else {
      cell += c;
    }
  }
  if (!trim(cell).empty()) cells.push_back(trim(cell));  // a row without its closing pipe
  return cells;
}

MarkdownTable::MarkdownTable(std::vector<std::string> header) : header_(std::move(header)) {
  if (header_.empty()) throw InvalidInput("a markdown table needs at least one column");
}

MarkdownTable& MarkdownTable::row(std::vector<std::string> cells) {
  if (cells.size() != header_.size())
    throw InvalidInput("markdown table row with " + std::to_string(cells.size()) +
                       " cells, the header has " + std::to_string(header_.size()) + ", " +
                       header_.front());
  rows_.push_back(std::move(cells));
  return *this;
}

std::string MarkdownTable::text() const {
  auto line = [](const std::vector<std::string>& cells) {
    std::string s = "|";
    for (const auto& c : cells) s += " " + markdown_cell(c) + " |";
    return s + "\n";
  };
  std::string out = line(header_) + "|";
  for (std::size_t k = 0; k < header_.size(); ++k) out += "---|";
  out += "\n";
  for (const auto& r : rows_) out += line(r);
  return out;
}

}  // namespace maglev
