#pragma once
/// @file Strict reading of one TOML section into a plain struct: every key has a type and a range,
/// an unknown key, a wrong type or an out-of-range value throws InvalidInput naming the key
/// ("<what>, <section>.<key> in <file>"), as INTERFACES.md asks (exit 2).
#include <toml++/toml.h>
#include <initializer_list>
#include <set>
#include <string>
#include <string_view>

namespace maglev::sim {

/// Reads the keys of one section (a TOML table, possibly absent). Call finish() after the last
/// read: it refuses every key that was not read.
class TomlSection {
 public:
  /// `table` may be null (section absent: every value keeps its default). `where` names the
  /// configuration file for messages.
  TomlSection(const toml::table* table, std::string section, std::string where);

  /// A real number (TOML float or integer) in [lo, hi]; keeps `out` when the key is absent.
  void number(std::string_view key, double& out, double lo, double hi);
  /// An integer in [lo, hi].
  void integer(std::string_view key, long long& out, long long lo, long long hi);
  void integer(std::string_view key, int& out, int lo, int hi);
  /// A boolean.
  void boolean(std::string_view key, bool& out);
  /// A string, one of `allowed` (when not empty).
  void text(std::string_view key, std::string& out,
            std::initializer_list<std::string_view> allowed);
  /// A non-empty array of real numbers, each in [lo, hi], at most `max_size` long.
  void number_list(std::string_view key, std::vector<double>& out, double lo, double hi,
                   std::size_t max_size);
  /// A non-empty array of strings, each one of `allowed`.
  void text_list(std::string_view key, std::vector<std::string>& out,
                 std::initializer_list<std::string_view> allowed);
  /// Refuses any key of the section not read so far.
  void finish() const;

  /// "section.key in file" for messages.
  std::string where(std::string_view key) const;

 private:
  const toml::node* find(std::string_view key);
  [[noreturn]] void fail(std::string_view key, const std::string& what) const;

  const toml::table* table_;
  std::string section_;
  std::string file_;
  std::set<std::string, std::less<>> read_;
};

/// Refuses a top-level key of `root` that is not in `allowed` (a section name or a value).
void refuse_unknown_sections(const toml::table& root,
                             std::initializer_list<std::string_view> allowed,
                             const std::string& where);

/// The sub-table `name` of `root`, null when absent; InvalidInput when `name` is not a table.
const toml::table* section_table(const toml::table& root, std::string_view name,
                                 const std::string& where);

/// Parses a TOML document; InvalidInput "invalid TOML: <reason>, <file> line L column C".
toml::table parse_toml_file(const std::string& path);
toml::table parse_toml_text(std::string_view text, const std::string& where);

}  // namespace maglev::sim
