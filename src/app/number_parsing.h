#pragma once
/// @file Strict parsing of numbers given on the command line (`--ts 0.01`, `--w 1,2,3`): the
/// whole text must be one finite decimal number (std::from_chars), so that "1e999", "nan",
/// "0x10" or "1,,2" are refused with a message "<what>, command line, <option>" (exit 2).
#include <charconv>
#include <cmath>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "core/checks.h"
#include "core/errors.h"

namespace maglev::app {

/// "command line, <option>": where a message about an option's value points.
inline std::string option_where(std::string_view option) {
  return "command line, " + std::string(option);
}

/// One finite number; InvalidInput "<what>, command line, <option>" otherwise.
inline double parse_number(std::string_view text, std::string_view option) {
  std::string_view s = text;
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  double x = 0.0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
  const std::string shown = "\"" + capped_text(text, 40) + "\", ";
  if (s.empty() || ec == std::errc::invalid_argument || ptr != s.data() + s.size())
    throw InvalidInput("not a number " + shown + option_where(option));
  if (ec == std::errc::result_out_of_range)
    throw InvalidInput("number out of range " + shown + option_where(option));
  if (!std::isfinite(x)) throw InvalidInput("not a finite number " + shown + option_where(option));
  return x;
}

/// One whole number (decimal digits, optional sign); InvalidInput naming the option otherwise.
inline long long parse_integer(std::string_view text, std::string_view option) {
  std::string_view s = text;
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  long long x = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
  const std::string shown = "\"" + capped_text(text, 40) + "\", ";
  if (s.empty() || ec == std::errc::invalid_argument || ptr != s.data() + s.size())
    throw InvalidInput("not a whole number " + shown + option_where(option));
  if (ec == std::errc::result_out_of_range)
    throw InvalidInput("number out of range " + shown + option_where(option));
  return x;
}

/// A comma-separated list of finite numbers (at least one, at most `max_count`).
inline std::vector<double> parse_number_list(std::string_view text, std::string_view option,
                                             std::size_t max_count) {
  std::vector<double> v;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = text.find(',', start);
    const std::string_view item = text.substr(
        start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    if (v.size() >= max_count)
      throw InvalidInput("more than " + std::to_string(max_count) + " numbers, " +
                         option_where(option));
    v.push_back(parse_number(item, std::string(option) + " item " + std::to_string(v.size() + 1)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return v;
}

}  // namespace maglev::app
