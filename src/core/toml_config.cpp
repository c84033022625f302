#include "core/toml_config.h"

#include <cmath>
#include <sstream>

#include "core/errors.h"
#include "core/number_text.h"
#include "core/text_file.h"

namespace maglev::config {

namespace {

/// About 80 characters of an echoed text: longer ones are cut at a UTF-8 character boundary.
constexpr std::size_t kEchoLimit = 80;

std::string capped(std::string_view text) {
  if (text.size() <= kEchoLimit) return std::string(text);
  std::size_t cut = kEchoLimit - 3;
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0u) == 0x80u) --cut;
  return std::string(text.substr(0, cut)) + "...";
}

/// Comment lines are wrapped at this width (the repository's line length).
constexpr std::size_t kCommentWidth = 100;

}  // namespace

Place Place::child(std::string_view name) const {
  return {key.empty() ? std::string(name) : key + "." + std::string(name), file};
}

Place Place::entry(std::size_t index) const {
  return {key + "[" + std::to_string(index) + "]", file};
}

void fail(const std::string& what, const Place& at) {
  throw InvalidInput(what + ", " + capped(at.key) + " in " + at.file);
}

std::string quoted(std::string_view text) { return "\"" + capped(text) + "\""; }

bool Range::contains(double v) const {
  return (open_lo ? v > lo : v >= lo) && (open_hi ? v < hi : v <= hi);
}

std::string Range::text() const {
  return std::string(open_lo ? "(" : "[") + shortest_text(lo) + ", " + shortest_text(hi) +
         (open_hi ? ")" : "]");
}

double read_number(const toml::node& node, const Range& range, const Place& at) {
  double v = 0.0;
  if (const auto* f = node.as_floating_point())
    v = f->get();
  else if (const auto* i = node.as_integer())
    v = static_cast<double>(i->get());
  else
    fail("wrong type (expected a number)", at);
  if (!std::isfinite(v)) fail("not a finite number", at);
  if (!range.contains(v)) fail("value " + shortest_text(v) + " out of range " + range.text(), at);
  return v;
}

long long read_integer(const toml::node& node, long long lo, long long hi, const Place& at) {
  const auto* i = node.as_integer();
  if (i == nullptr) fail("wrong type (expected an integer)", at);
  const long long v = i->get();
  if (v < lo || v > hi)
    fail("value " + std::to_string(v) + " out of range [" + std::to_string(lo) + ", " +
             std::to_string(hi) + "]",
         at);
  return v;
}

bool read_boolean(const toml::node& node, const Place& at) {
  const auto* b = node.as_boolean();
  if (b == nullptr) fail("wrong type (expected true or false)", at);
  return b->get();
}

std::size_t read_choice(const toml::node& node, const std::vector<std::string>& names,
                        const Place& at) {
  const auto* s = node.as_string();
  if (s == nullptr) fail("wrong type (expected a string)", at);
  for (std::size_t i = 0; i < names.size(); ++i)
    if (s->get() == names[i]) return i;
  fail("value " + quoted(s->get()) + " not one of " + choice_text(names), at);
}

const toml::array& read_array(const toml::node& node, std::size_t min_size, std::size_t max_size,
                              const Place& at) {
  const auto* a = node.as_array();
  if (a == nullptr) fail("wrong type (expected an array)", at);
  if (a->size() < min_size || a->size() > max_size)
    fail("wrong length (" + std::to_string(a->size()) + " entries, expected " +
             (min_size == max_size ? std::to_string(min_size)
                                   : std::to_string(min_size) + " to " + std::to_string(max_size)) +
             ")",
         at);
  return *a;
}

const toml::table& read_table(const toml::node& node, const Place& at) {
  const auto* t = node.as_table();
  if (t == nullptr) fail("wrong type (expected a table)", at);
  return *t;
}

std::string choice_text(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : " | ") + n;
  return s;
}

toml::table parse_toml_text(std::string_view text, const std::string& file) {
  try {
    return toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw InvalidInput("invalid TOML (" + capped(e.description()) + "), " + file + " line " +
                       std::to_string(b.line) + " column " + std::to_string(b.column));
  }
}

toml::table parse_toml_file(const std::string& path) {
  constexpr std::size_t kMaxConfigBytes = 16u << 20;  // a configuration is a few kB
  return parse_toml_text(read_text_file(path, kMaxConfigBytes), path);
}

std::string toml_text(const toml::table& table) {
  std::ostringstream s;
  s << toml::toml_formatter(table) << "\n";
  return s.str();
}

std::string value_text(const toml::node& value) {
  if (const auto* f = value.as_floating_point()) {
    std::string t = shortest_text(f->get());
    if (t.find_first_of(".eEin") == std::string::npos) t += ".0";  // 90 would read as an integer
    return t;
  }
  if (const auto* i = value.as_integer()) return std::to_string(i->get());
  if (const auto* b = value.as_boolean()) return b->get() ? "true" : "false";
  if (const auto* a = value.as_array()) {
    std::string t = "[";
    for (std::size_t k = 0; k < a->size(); ++k) t += (k ? ", " : " ") + value_text(*a->get(k));
    return t + " ]";
  }
  std::ostringstream s;  // strings (and anything else) as toml++ writes them
  s << toml::toml_formatter(value);
  return s.str();
}

void DocumentWriter::comment(std::string_view text) {
  std::string line = "#";
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find(' ', start);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view word = text.substr(start, end - start);
    if (line.size() > 1 && line.size() + 1 + word.size() > kCommentWidth) {
      out_ += line + "\n";
      line = "#";
    }
    line += " ";
    line += word;
    start = end + 1;
  }
  out_ += line + "\n";
}

void DocumentWriter::begin_table(const Place& at, std::string_view doc) {
  if (!out_.empty()) out_ += "\n";
  if (!doc.empty()) comment(doc);
  if (!at.key.empty()) out_ += "[" + at.key + "]\n";
}

void DocumentWriter::value(const KeyDoc& doc, const toml::node& value, bool brief) {
  if (!brief)
    comment(doc.doc + "." + (doc.unit.empty() ? "" : " Unit: " + doc.unit + ".") +
            " Allowed: " + doc.allowed + ".");
  out_ += doc.name + " = " + value_text(value) + "\n";
}

}  // namespace maglev::config
