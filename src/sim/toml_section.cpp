#include "sim/toml_section.h"
#include "core/text_file.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/errors.h"

namespace maglev::sim {

namespace {
std::string number_text(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}
}  // namespace

TomlSection::TomlSection(const toml::table* table, std::string section, std::string where)
    : table_(table), section_(std::move(section)), file_(std::move(where)) {}

std::string TomlSection::where(std::string_view key) const {
  return section_ + "." + std::string(key) + " in " + file_;
}

void TomlSection::fail(std::string_view key, const std::string& what) const {
  throw InvalidInput(what + ", " + where(key));
}

const toml::node* TomlSection::find(std::string_view key) {
  read_.emplace(key);
  if (table_ == nullptr) return nullptr;
  return table_->get(key);
}

void TomlSection::number(std::string_view key, double& out, double lo, double hi) {
  const toml::node* n = find(key);
  if (n == nullptr) return;
  double v = 0;
  if (const auto* f = n->as_floating_point()) {
    v = f->get();
  } else if (const auto* i = n->as_integer()) {
    v = static_cast<double>(i->get());
  } else {
    fail(key, "wrong type (expected a number)");
  }
  if (!std::isfinite(v)) fail(key, "not a finite number");
  if (v < lo || v > hi)
    fail(key, "value " + number_text(v) + " out of range [" + number_text(lo) + ", " +
                  number_text(hi) + "]");
  out = v;
}

void TomlSection::integer(std::string_view key, long long& out, long long lo, long long hi) {
  const toml::node* n = find(key);
  if (n == nullptr) return;
  const auto* i = n->as_integer();
  if (i == nullptr) fail(key, "wrong type (expected an integer)");
  const long long v = i->get();
  if (v < lo || v > hi)
    fail(key, "value " + std::to_string(v) + " out of range [" + std::to_string(lo) + ", " +
                  std::to_string(hi) + "]");
  out = v;
}

void TomlSection::integer(std::string_view key, int& out, int lo, int hi) {
  long long v = out;
  integer(key, v, lo, hi);
  out = static_cast<int>(v);
}

void TomlSection::boolean(std::string_view key, bool& out) {
  const toml::node* n = find(key);
  if (n == nullptr) return;
  const auto* b = n->as_boolean();
  if (b == nullptr) fail(key, "wrong type (expected true or false)");
  out = b->get();
}

void TomlSection::text(std::string_view key, std::string& out,
                       std::initializer_list<std::string_view> allowed) {
  const toml::node* n = find(key);
  if (n == nullptr) return;
  const auto* s = n->as_string();
  if (s == nullptr) fail(key, "wrong type (expected a string)");
  const std::string v = s->get();
  if (allowed.size() > 0) {
    bool ok = false;
    std::string list;
    for (auto a : allowed) {
      ok = ok || v == a;
      list += (list.empty() ? "" : "|") + std::string(a);
    }
    if (!ok) fail(key, "value \"" + v + "\" not one of " + list);
  }
  out = v;
}

void TomlSection::number_list(std::string_view key, std::vector<double>& out, double lo, double hi,
                              std::size_t max_size) {
  const toml::node* n = find(key);
  if (n == nullptr) return;
  const auto* a = n->as_array();
  if (a == nullptr) fail(key, "wrong type (expected an array of numbers)");
  if (a->empty()) fail(key, "empty array");
  if (a->size() > max_size) fail(key, "more than " + std::to_string(max_size) + " entries");
  std::vector<double> v;
  for (std::size_t k = 0; k < a->size(); ++k) {
    const toml::node& e = *a->get(k);
    double x = 0;
    if (const auto* f = e.as_floating_point()) {
      x = f->get();
    } else if (const auto* i = e.as_integer()) {
      x = static_cast<double>(i->get());
    } else {
      fail(key, "wrong type of entry " + std::to_string(k) + " (expected a number)");
    }
    if (!std::isfinite(x) || x < lo || x > hi)
      fail(key, "entry " + std::to_string(k) + " = " + number_text(x) + " out of range [" +
                    number_text(lo) + ", " + number_text(hi) + "]");
    v.push_back(x);
  }
  out = std::move(v);
}

void TomlSection::text_list(std::string_view key, std::vector<std::string>& out,
                            std::initializer_list<std::string_view> allowed) {
  const toml::node* n = find(key);
  if (n == nullptr) return;
  const auto* a = n->as_array();
  if (a == nullptr) fail(key, "wrong type (expected an array of strings)");
  if (a->empty()) fail(key, "empty array");
  std::vector<std::string> v;
  for (std::size_t k = 0; k < a->size(); ++k) {
    const auto* s = a->get(k)->as_string();
    if (s == nullptr)
      fail(key, "wrong type of entry " + std::to_string(k) + " (expected a string)");
    bool ok = false;
    std::string list;
    for (auto al : allowed) {
      ok = ok || s->get() == al;
      list += (list.empty() ? "" : "|") + std::string(al);
    }
    if (!ok) fail(key, "entry \"" + s->get() + "\" not one of " + list);
    v.push_back(s->get());
  }
  out = std::move(v);
}

void TomlSection::finish() const {
  if (table_ == nullptr) return;
  for (auto&& [k, v] : *table_) {
    (void)v;
    if (read_.find(k.str()) == read_.end()) fail(k.str(), "unknown key");
  }
}

void refuse_unknown_sections(const toml::table& root,
                             std::initializer_list<std::string_view> allowed,
                             const std::string& where) {
  for (auto&& [k, v] : root) {
    (void)v;
    bool ok = false;
    for (auto a : allowed) ok = ok || k.str() == a;
    if (!ok) throw InvalidInput("unknown key, " + std::string(k.str()) + " in " + where);
  }
}

const toml::table* section_table(const toml::table& root, std::string_view name,
                                 const std::string& where) {
  const toml::node* n = root.get(name);
  if (n == nullptr) return nullptr;
  const auto* t = n->as_table();
  if (t == nullptr)
    throw InvalidInput("wrong type (expected a [section]), " + std::string(name) + " in " + where);
  return t;
}

toml::table parse_toml_text(std::string_view text, const std::string& where) {
  try {
    return toml::parse(text, where);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw InvalidInput("invalid TOML (" + std::string(e.description()) + "), " + where + " line " +
                       std::to_string(b.line) + " column " + std::to_string(b.column));
  }
}

toml::table parse_toml_file(const std::string& path) {
  constexpr std::size_t kMaxConfigBytes = 16u << 20;  // a configuration is a few kB
  return parse_toml_text(read_text_file(path, kMaxConfigBytes), path);
}

}  // namespace maglev::sim
