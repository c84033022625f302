// Key tables: one list of keys reads, writes and documents a struct; every error has the one
// form "what, key in file".
#include "core/toml_config.h"

#include <gtest/gtest.h>

#include "core/errors.h"

namespace maglev::config {
namespace {

enum class Mode { kSlow, kFast };

struct Inner {
  double gain = 1.5;
};

struct Outer {
  double rate_hz = 100.0;
  int count = 3;
  bool on = true;
  Mode mode = Mode::kSlow;
  std::string name = "a";
  std::array<double, 2> pair = {0.5, 0.25};
  std::vector<double> list = {1.0};
  std::array<Inner, 2> sides{};
  Inner inner;
};

constexpr std::array<std::string_view, 2> kModes = {"slow", "fast"};
constexpr std::array<std::string_view, 2> kSides = {"left", "right"};

const KeyTable<Outer>& outer_keys() {
  static const KeyTable<Inner> inner =
      KeyTable<Inner>("Inner table.")
          .number("gain", &Inner::gain, Range::above(0.0, 10.0), "V/V", "the gain");
  static const KeyTable<Outer> keys =
      KeyTable<Outer>("Outer table.")
          .number("rate_hz", &Outer::rate_hz, Range::closed(1.0, 1000.0), "Hz", "the rate")
          .integer("count", &Outer::count, 1, 9, "", "how many")
          .boolean("on", &Outer::on, "switch")
          .choice("mode", &Outer::mode, kModes, "speed")
          .choice("name", &Outer::name, {"a", "b"}, "a name")
          .numbers("pair", &Outer::pair, Range::open(0.0, 1.0), "", "p, q", "two numbers")
          .number_list("list", &Outer::list, Range::closed(0.0, 5.0), 3, "s", "some times")
          .tables(kSides, &Outer::sides, inner)
          .table("inner", &Outer::inner, inner)
          .passed_over("other")
          .check([](const Outer& o, const Place& at) {
            if (o.count > 5 && !o.on) fail("count above 5 needs on", at.child("count"));
          });
  return keys;
}

Outer read(std::string_view text) {
  Outer o;
  outer_keys().read(parse_toml_text(text, "f.toml"), o, {"outer", "f.toml"});
  return o;
}

std::string error_of(std::string_view text) {
  try {
    read(text);
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "accepted";
}

TEST(KeyTable, ReadsPresentKeysAndKeepsAbsentOnes) {
  const Outer o = read(
      "rate_hz = 200\ncount = 4\non = false\nmode = 'fast'\npair = [0.1, 0.9]\n"
      "list = [2, 3.5]\n[right]\ngain = 2.5\n[inner]\ngain = 7.0\n[other]\nanything = 1\n");
  EXPECT_EQ(o.rate_hz, 200.0);  // an integer reads as a number
  EXPECT_EQ(o.count, 4);
  EXPECT_FALSE(o.on);
  EXPECT_EQ(o.mode, Mode::kFast);
  EXPECT_EQ(o.name, "a");
  EXPECT_EQ(o.pair[1], 0.9);
  EXPECT_EQ(o.list, (std::vector<double>{2.0, 3.5}));
  EXPECT_EQ(o.sides[0].gain, 1.5);
  EXPECT_EQ(o.sides[1].gain, 2.5);
  EXPECT_EQ(o.inner.gain, 7.0);
}

TEST(KeyTable, EveryErrorNamesTheKeyAndTheFile) {
  EXPECT_EQ(error_of("rate = 1"), "unknown key, outer.rate in f.toml");
  EXPECT_EQ(error_of("rate_hz = 0.5"), "value 0.5 out of range [1, 1000], outer.rate_hz in f.toml");
  EXPECT_EQ(error_of("rate_hz = 'x'"), "wrong type (expected a number), outer.rate_hz in f.toml");
  EXPECT_EQ(error_of("rate_hz = inf"), "not a finite number, outer.rate_hz in f.toml");
  EXPECT_EQ(error_of("count = 10"), "value 10 out of range [1, 9], outer.count in f.toml");
  EXPECT_EQ(error_of("count = 2.0"), "wrong type (expected an integer), outer.count in f.toml");
  EXPECT_EQ(error_of("on = 1"), "wrong type (expected true or false), outer.on in f.toml");
  EXPECT_EQ(error_of("mode = 'medium'"),
            "value \"medium\" not one of slow | fast, outer.mode in f.toml");
  EXPECT_EQ(error_of("pair = [0.5]"), "wrong length (1 entries, expected 2), outer.pair in f.toml");
  EXPECT_EQ(error_of("pair = [0.5, 1.0]"), "value 1 out of range (0, 1), outer.pair[1] in f.toml");
  EXPECT_EQ(error_of("list = [1, 2, 3, 4]"),
            "wrong length (4 entries, expected 1 to 3), outer.list in f.toml");
  EXPECT_EQ(error_of("inner = 3"), "wrong type (expected a table), outer.inner in f.toml");
  EXPECT_EQ(error_of("[left]\ngain = 0"),
            "value 0 out of range (0, 10], outer.left.gain in f.toml");
  EXPECT_EQ(error_of("count = 6\non = false"), "count above 5 needs on, outer.count in f.toml");
  EXPECT_EQ(error_of("[inner\n").substr(0, 14), "invalid TOML (");
  EXPECT_NE(error_of("[inner\n").find("), f.toml line 1 column 7"), std::string::npos);
}

TEST(KeyTable, EchoesAreCappedAtAboutEightyCharacters) {
  const std::string e = error_of("mode = '" + std::string(100000, 'x') + "'");
  EXPECT_EQ(e.substr(0, 7), "value \"");
  EXPECT_LT(e.size(), 140u);
  EXPECT_EQ(config::quoted(std::string(200, 'y')).size(), 82u);  // 77 + "..." + the two quotes
}

TEST(KeyTable, WritesEveryKeyAndReadsItBackExactly) {
  Outer o;
  o.rate_hz = 100.0 * (0.1 + 0.2);  // 30.000000000000004: needs all 17 digits
  o.pair = {1.0 / 3.0, 2.0 / 3.0};
  o.sides[1].gain = 9.999999999999998;
  o.mode = Mode::kFast;
  const toml::table t = outer_keys().write(o);
  EXPECT_EQ(t.size(), 10u);  // every key and sub-table; "other" is passed over, not written
  Outer back;
  back.rate_hz = 5.0;
  outer_keys().read(t, back, {"outer", "written"});
  EXPECT_EQ(toml_text(outer_keys().write(back)), toml_text(t));
  EXPECT_EQ(back.rate_hz, o.rate_hz);
  EXPECT_EQ(back.pair, o.pair);
  EXPECT_EQ(back.sides[1].gain, o.sides[1].gain);
}

TEST(KeyTable, DocumentsEachKeyOnceWithUnitAndAllowedValues) {
  DocumentWriter w;
  Outer o;
  o.rate_hz = 1e-4 * 1e6;
  outer_keys().document(o, w, {"outer", ""});
  const std::string text = w.text();
  EXPECT_EQ(text.substr(0, 72),
            "# Outer table.\n[outer]\n# the rate. Unit: Hz. Allowed: [1, 1000].\nrate_hz");
  EXPECT_NE(text.find("rate_hz = 100.0\n"), std::string::npos) << text;
  EXPECT_NE(text.find("# speed. Allowed: slow | fast.\nmode = 'slow'\n"), std::string::npos);
  EXPECT_NE(text.find("pair = [ 0.5, 0.25 ]\n"), std::string::npos);
  // The table repeated per side describes its key at its first appearance only.
  EXPECT_NE(text.find("[outer.left]\n# the gain. Unit: V/V. Allowed: (0, 10].\ngain = 1.5\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("[outer.right]\ngain = 1.5\n"), std::string::npos) << text;
  // The documented text reads back to the values it documents.
  Outer back;
  back.count = 9;
  outer_keys().read(*parse_toml_text(text, "doc").get("outer")->as_table(), back, {"outer", "doc"});
  EXPECT_EQ(toml_text(outer_keys().write(back)), toml_text(outer_keys().write(o)));
}

TEST(KeyTable, DescribesEveryKeyByItsFullName) {
  std::vector<KeyDoc> docs;
  outer_keys().describe(docs, {"outer", ""});
  ASSERT_EQ(docs.size(), 10u);  // 7 values + left.gain + right.gain + inner.gain
  EXPECT_EQ(docs[3].name, "outer.mode");
  EXPECT_EQ(docs[3].choices, (std::vector<std::string>{"slow", "fast"}));
  EXPECT_EQ(docs[7].name, "outer.left.gain");
  EXPECT_EQ(docs[9].name, "outer.inner.gain");
}

}  // namespace
}  // namespace maglev::config
