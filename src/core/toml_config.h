#pragma once
/// @file Configuration files in TOML (toml++): one key table per section drives reading, writing
/// and the documentation of every key.
///
/// A KeyTable<S> lists the keys of one TOML table and, for each, the member of the plain struct S
/// it fills, its type, its range or allowed values, its unit and a one-line description. From
/// that one list come:
///  - read(): every key present is checked and stored; an absent key keeps the struct's value
///    (its default); an unknown key or section is refused;
///  - write(): every key, as the toml::table a configuration file is printed from;
///  - document(): the commented TOML text that lists every key with its default, unit, range and
///    description (the shipped default configuration is this text).
///
/// Every configuration error is InvalidInput in INTERFACES.md's one form "what, where":
///   "<what is wrong>, <section.key> in <file>"
/// e.g. "value 500 out of range [1000, 20000], controller.sample_rate_hz in run.toml". An echoed
/// value or key is cut to about 80 characters.
#include <toml++/toml.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace maglev::config {

/// Where a value sits: its dotted key inside the file ("controller.pid.x.kp", empty at the
/// root), and the file (or, for a configuration built in code, the function that checks it).
struct Place {
  std::string key;
  std::string file;

  Place child(std::string_view name) const;  ///< key.name (name alone at the root)
  Place entry(std::size_t index) const;      ///< key[index]
};

/// Throws InvalidInput "<what>, <key> in <file>" (the key cut to about 80 characters).
[[noreturn]] void fail(const std::string& what, const Place& at);

/// `text` in double quotes for a message, cut to about 80 characters ("…" marks the cut).
std::string quoted(std::string_view text);

/// An interval of allowed real values; each end open or closed.
struct Range {
  double lo = 0.0;
  double hi = 0.0;
  bool open_lo = false;
  bool open_hi = false;

  static constexpr Range closed(double lo, double hi) { return {lo, hi, false, false}; }
  /// (lo, hi]
  static constexpr Range above(double lo, double hi) { return {lo, hi, true, false}; }
  /// (lo, hi)
  static constexpr Range open(double lo, double hi) { return {lo, hi, true, true}; }

  bool contains(double v) const;
  /// "[1000, 20000]", "(0, 10]" (numbers as shortest_text).
  std::string text() const;
};

/// Description of one key, for the documented file.
struct KeyDoc {
  std::string name;
  std::string unit;     ///< "Hz", "m", "" when dimensionless
  std::string allowed;  ///< "[1000, 20000]", "pid | mrhinf", "true or false", ...
  std::string doc;      ///< one line: what the key sets and why its default is what it is
  std::vector<std::string> choices;  ///< the allowed strings of a choice (empty otherwise)
};

// --- the checks every value kind shares (toml_config.cpp) -----------------------------------

/// A finite real number (a TOML float or integer) in `range`.
double read_number(const toml::node& node, const Range& range, const Place& at);
/// An integer in [lo, hi].
long long read_integer(const toml::node& node, long long lo, long long hi, const Place& at);
bool read_boolean(const toml::node& node, const Place& at);
/// The index in `names` of the string `node`.
std::size_t read_choice(const toml::node& node, const std::vector<std::string>& names,
                        const Place& at);
/// An array of min_size … max_size entries.
const toml::array& read_array(const toml::node& node, std::size_t min_size, std::size_t max_size,
                              const Place& at);
/// A table ([section] or [section.sub]).
const toml::table& read_table(const toml::node& node, const Place& at);

/// "a | b | c".
std::string choice_text(const std::vector<std::string>& names);

/// Parses TOML text: InvalidInput "invalid TOML (<reason>), <file> line L column C".
toml::table parse_toml_text(std::string_view text, const std::string& file);
/// Reads and parses a configuration file (at most a few MB; core/text_file.h).
toml::table parse_toml_file(const std::string& path);
/// The text of a table in toml++'s own format (keys sorted, sub-tables indented), newline-ended.
std::string toml_text(const toml::table& table);

/// Builds the commented TOML text of a key table (KeyTable::document).
class DocumentWriter {
 public:
  /// Starts a table: a blank line, its description as comments, then [key] (nothing at the root).
  void begin_table(const Place& at, std::string_view doc);
  /// One key: "<doc>. Unit: <unit>. Allowed: <allowed>." as comments (unless `brief`), then
  /// `name = value`.
  void value(const KeyDoc& doc, const toml::node& value, bool brief);
  /// True the first time `table` is documented: repeated tables (one per axis) describe their
  /// keys once.
  bool first_time(const void* table) { return described_.insert(table).second; }
  std::string text() const { return out_; }

 private:
  void comment(std::string_view text);
  std::string out_;
  std::set<const void*> described_;
};

/// The TOML text of one value as the documented file writes it: floats in their shortest exact
/// form with a decimal point or exponent (90.0, 1e-07), strings in single quotes.
std::string value_text(const toml::node& value);

/// The key table of one TOML table whose values live in the struct S.
template <class S>
class KeyTable {
 public:
  using Check = std::function<void(const S&, const Place&)>;

  /// `doc` describes the table in the documented file (may be empty).
  explicit KeyTable(std::string doc = {}) : doc_(std::move(doc)) {}

  /// A real number in `range`.
  KeyTable& number(std::string_view name, double S::*member, Range range, std::string_view unit,
                   std::string_view doc) {
    return add_value(
        {std::string(name), std::string(unit), range.text(), std::string(doc), {}},
        [member, range](const toml::node& n, S& s, const Place& at) {
          s.*member = read_number(n, range, at);
        },
        [member](const S& s, toml::table& t, std::string_view k) { t.insert(k, s.*member); });
  }

  /// An integer in [lo, hi] (any integer member type).
  template <class I>
  KeyTable& integer(std::string_view name, I S::*member, long long lo, long long hi,
                    std::string_view unit, std::string_view doc) {
    return add_value(
        {std::string(name),
         std::string(unit),
         "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]",
         std::string(doc),
         {}},
        [member, lo, hi](const toml::node& n, S& s, const Place& at) {
          s.*member = static_cast<I>(read_integer(n, lo, hi, at));
        },
        [member](const S& s, toml::table& t, std::string_view k) {
          t.insert(k, static_cast<std::int64_t>(s.*member));
        });
  }

  KeyTable& boolean(std::string_view name, bool S::*member, std::string_view doc) {
    return add_value(
        {std::string(name), "", "true or false", std::string(doc), {}},
        [member](const toml::node& n, S& s, const Place& at) { s.*member = read_boolean(n, at); },
        [member](const S& s, toml::table& t, std::string_view k) { t.insert(k, s.*member); });
  }

  /// One of `names`, stored as the enumerator whose value is its index.
  template <class E, std::size_t N>
  KeyTable& choice(std::string_view name, E S::*member,
                   const std::array<std::string_view, N>& names, std::string_view doc) {
    std::vector<std::string> v(names.begin(), names.end());
    return add_value(
        {std::string(name), "", choice_text(v), std::string(doc), v},
        [member, v](const toml::node& n, S& s, const Place& at) {
          s.*member = static_cast<E>(read_choice(n, v, at));
        },
        [member, v](const S& s, toml::table& t, std::string_view k) {
          t.insert(k, v[static_cast<std::size_t>(s.*member)]);
        });
  }

  /// One of `names`, stored as the string.
  KeyTable& choice(std::string_view name, std::string S::*member, std::vector<std::string> names,
                   std::string_view doc) {
    return add_value(
        {std::string(name), "", choice_text(names), std::string(doc), names},
        [member, names](const toml::node& n, S& s, const Place& at) {
          s.*member = names[read_choice(n, names, at)];
        },
        [member](const S& s, toml::table& t, std::string_view k) { t.insert(k, s.*member); });
  }

  /// Exactly N real numbers, each in `range` (`entries` names them, e.g. the axes).
  template <std::size_t N>
  KeyTable& numbers(std::string_view name, std::array<double, N> S::*member, Range range,
                    std::string_view unit, std::string_view entries, std::string_view doc) {
    return add_value(
        {std::string(name),
         std::string(unit),
         std::to_string(N) + " numbers [" + std::string(entries) + "], each in " + range.text(),
         std::string(doc),
         {}},
        [member, range](const toml::node& n, S& s, const Place& at) {
          const toml::array& a = read_array(n, N, N, at);
          for (std::size_t i = 0; i < N; ++i)
            (s.*member)[i] = read_number(*a.get(i), range, at.entry(i));
        },
        [member](const S& s, toml::table& t, std::string_view k) {
          t.insert(k, number_array(s.*member));
        });
  }

  /// 1 … max_size real numbers, each in `range`.
  KeyTable& number_list(std::string_view name, std::vector<double> S::*member, Range range,
                        std::size_t max_size, std::string_view unit, std::string_view doc) {
    return add_value(
        {std::string(name),
         std::string(unit),
         "1 to " + std::to_string(max_size) + " numbers, each in " + range.text(),
         std::string(doc),
         {}},
        [member, range, max_size](const toml::node& n, S& s, const Place& at) {
          const toml::array& a = read_array(n, 1, max_size, at);
          std::vector<double> v;
          for (std::size_t i = 0; i < a.size(); ++i)
            v.push_back(read_number(*a.get(i), range, at.entry(i)));
          s.*member = std::move(v);
        },
        [member](const S& s, toml::table& t, std::string_view k) {
          t.insert(k, number_array(s.*member));
        });
  }

  /// 1 … names.size() strings, each one of `names`.
  KeyTable& choice_list(std::string_view name, std::vector<std::string> S::*member,
                        std::vector<std::string> names, std::string_view doc) {
    return add_value(
        {std::string(name), "", "a list of " + choice_text(names), std::string(doc), names},
        [member, names](const toml::node& n, S& s, const Place& at) {
          const toml::array& a = read_array(n, 1, names.size(), at);
          std::vector<std::string> v;
          for (std::size_t i = 0; i < a.size(); ++i)
            v.push_back(names[read_choice(*a.get(i), names, at.entry(i))]);
          s.*member = std::move(v);
        },
        [member](const S& s, toml::table& t, std::string_view k) {
          toml::array a;
          for (const std::string& x : s.*member) a.push_back(x);
          t.insert(k, std::move(a));
        });
  }

  /// A sub-table [name] whose keys are `keys`, filling the member.
  template <class T>
  KeyTable& table(std::string_view name, T S::*member, const KeyTable<T>& keys) {
    tables_.push_back(
        {std::string(name),
         [member, keys](const toml::node& n, S& s, const Place& at) {
           keys.read(read_table(n, at), s.*member, at);
         },
         [member, keys](const S& s, toml::table& t, std::string_view k) {
           t.insert(k, keys.write(s.*member));
         },
         [member, keys](const S& s, DocumentWriter& w, const Place& at) {
           keys.document(s.*member, w, at);
         },
         [keys](std::vector<KeyDoc>& out, const Place& at) { keys.describe(out, at); }});
    return *this;
  }

  /// One sub-table per entry of an array member, named `names` (e.g. [model.x] … [model.theta]).
  template <class T, std::size_t N>
  KeyTable& tables(const std::array<std::string_view, N>& names, std::array<T, N> S::*member,
                   const KeyTable<T>& keys) {
    for (std::size_t i = 0; i < N; ++i) {
      tables_.push_back(
          {std::string(names[i]),
           [member, keys, i](const toml::node& n, S& s, const Place& at) {
             keys.read(read_table(n, at), (s.*member)[i], at);
           },
           [member, keys, i](const S& s, toml::table& t, std::string_view k) {
             t.insert(k, keys.write((s.*member)[i]));
           },
           [member, keys, i](const S& s, DocumentWriter& w, const Place& at) {
             keys.document((s.*member)[i], w, at);
           },
           [keys](std::vector<KeyDoc>& out, const Place& at) { keys.describe(out, at); }});
    }
    return *this;
  }

  /// A known table this reader passes over (it belongs to a reader of another layer).
  KeyTable& passed_over(std::string_view name) {
    passed_over_.insert(std::string(name));
    return *this;
  }

  /// A check across keys, run after the table is read (InvalidInput through fail()).
  KeyTable& check(Check c) {
    checks_.push_back(std::move(c));
    return *this;
  }

  /// Reads `t` into `out`: each key present is checked and stored, an absent one keeps its value
  /// in `out`; then the checks run. `at` is the table's own place.
  void read(const toml::table& t, S& out, const Place& at) const {
    for (auto&& [k, node] : t) {
      const std::string_view name = k.str();
      const Place here = at.child(name);
      if (const ValueEntry* v = find(values_, name))
        v->read(node, out, here);
      else if (const TableEntry* s = find(tables_, name))
        s->read(node, out, here);
      else if (!passed_over_.count(std::string(name)))
        fail(at.key.empty() ? "unknown section" : "unknown key", here);
    }
    for (const Check& c : checks_) c(out, at);
  }

  /// Every key of `s`.
  toml::table write(const S& s) const {
    toml::table t;
    for (const ValueEntry& v : values_) v.write(s, t, v.doc.name);
    for (const TableEntry& e : tables_) e.write(s, t, e.name);
    return t;
  }

  /// The commented TOML text of `s` under `at` (its keys first, then its sub-tables).
  void document(const S& s, DocumentWriter& w, const Place& at) const {
    w.begin_table(at, doc_);
    const bool brief = !w.first_time(this_id());
    toml::table values;
    for (const ValueEntry& v : values_) v.write(s, values, v.doc.name);
    for (const ValueEntry& v : values_) w.value(v.doc, *values.get(v.doc.name), brief);
    for (const TableEntry& e : tables_) e.document(s, w, at.child(e.name));
  }

  /// Appends every key under `at`, sub-tables included, named by its full dotted key.
  void describe(std::vector<KeyDoc>& out, const Place& at) const {
    for (const ValueEntry& v : values_) {
      out.push_back(v.doc);
      out.back().name = at.child(v.doc.name).key;
    }
    for (const TableEntry& e : tables_) e.describe(out, at.child(e.name));
  }

 private:
  using Reader = std::function<void(const toml::node&, S&, const Place&)>;
  /// Inserts the value of `s` into the table under the key.
  using Writer = std::function<void(const S&, toml::table&, std::string_view)>;
  struct ValueEntry {
    KeyDoc doc;
    Reader read;
    Writer write;
  };
  struct TableEntry {
    std::string name;
    Reader read;
    Writer write;
    std::function<void(const S&, DocumentWriter&, const Place&)> document;
    std::function<void(std::vector<KeyDoc>&, const Place&)> describe;
  };

  template <class E>
  static const E* find(const std::vector<E>& entries, std::string_view name) {
    for (const E& e : entries)
      if (name_of(e) == name) return &e;
    return nullptr;
  }
  static std::string_view name_of(const ValueEntry& e) { return e.doc.name; }
  static std::string_view name_of(const TableEntry& e) { return e.name; }

  template <class Numbers>
  static toml::array number_array(const Numbers& v) {
    toml::array a;
    for (double x : v) a.push_back(x);
    return a;
  }

  KeyTable& add_value(KeyDoc doc, Reader read, Writer write) {
    values_.push_back({std::move(doc), std::move(read), std::move(write)});
    return *this;
  }

  /// Copies of a table (captured by its parent) describe their keys once between them.
  const void* this_id() const { return id_.get(); }

  std::string doc_;
  std::vector<ValueEntry> values_;
  std::vector<TableEntry> tables_;
  std::set<std::string> passed_over_;
  std::vector<Check> checks_;
  std::shared_ptr<const int> id_ = std::make_shared<const int>(0);
};

}  // namespace maglev::config
