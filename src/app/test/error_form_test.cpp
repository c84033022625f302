// INTERFACES.md's error contract over every verb, one row per class of bad input: the exit code,
// nothing on stdout, and exactly one stderr line "error: <what>, <where>" matching a pattern.
// The classes are those of issue 17: the order what-then-where, a where for every option, no
// 309-digit numbers, echoed values capped near 80 characters, no CLI11 texts, duplicate JSON
// keys, results that overflow, a UTF-8 byte-order mark and a trailing blank line in CSV.
#include <gtest/gtest.h>

#include <regex>
#include <string>
#include <vector>

#include "app/test/run_program.h"

namespace {

using maglev::test::run_maglev;
using maglev::test::temp_file;

std::string data(const std::string& name) { return std::string(MAGLEV_TEST_DATA) + "/" + name; }

const std::string kSiso = R"re({"A": [[-1]], "B": [[1]], "C": [[1]], "D": [[0]]})re";
// A plant with 2 inputs and 2 outputs, so that --ncon/--nmeas 1 are in range.
const std::string kPlant2x2 =
    R"re({"A": [[-1]], "B": [[1, 1]], "C": [[1], [1]], "D": [[0, 0], [0, 0]]})re";
const std::string kCare = R"re({"A": [[-1]], "B": [[1]], "Q": [[1]], "R": [[1]]})re";

struct Row {
  std::vector<std::string> args;  ///< "@NAME" is replaced by the temporary file NAME
  int code;
  std::string pattern;  ///< ECMAScript regex the one stderr line (without "\n") must match
};

std::string file_for(const std::string& name) {
  if (name == "siso.json") return temp_file("ef_siso.json", kSiso);
  if (name == "plant.json") return temp_file("ef_plant.json", kPlant2x2);
  if (name == "care.json") return temp_file("ef_care.json", kCare);
  if (name == "dup.json")
    return temp_file("ef_dup.json",
                     R"re({"A": [[-1]], "A": [[-2]], "B": [[1]], "C": [[1]], "D": [[0]]})re");
  if (name == "dup_care.json")
    return temp_file("ef_dup_care.json",
                     R"re({"A": [[-1]], "B": [[1]], "Q": [[1]], "Q": [[2]], "R": [[1]]})re");
  if (name == "nan.json") return temp_file("ef_nan.json", "nan");
  if (name == "huge.json")
    // B and C of 1e308: C·B/(s + 1) at w = 1 overflows in the arithmetic (no pole there)
    return temp_file("ef_huge.json",
                     R"re({"A": [[-1]], "B": [[1e308]], "C": [[1e308]], "D": [[0]]})re");
  if (name == "long_key.json")
    return temp_file("ef_long_key.json", "{\"" + std::string(10000, 'k') +
                                             "\": 1, \"A\": [], "
                                             "\"B\": [], \"C\": [], \"D\": [[1]]}");
  if (name == "bad_header.csv")
    return temp_file("ef_bad_header.csv", std::string(5000, 'x') + "\n0\n");
  ADD_FAILURE() << "no file " << name;
  return name;
}

const std::vector<Row>& rows() {
  static const std::string digits309(309, '9');
  static const std::vector<Row> table = {
      // CLI11's texts replaced by ours
      {{"bogus"}, 2, R"re(error: unknown verb "bogus" \(one of c2d, .*\), command line)re"},
      {{}, 2, R"re(error: no verb given \(maglev --help lists them\), command line)re"},
      {{"c2d", "@siso.json"}, 2, R"re(error: missing --ts, command line, maglev c2d)re"},
      {{"c2d", "@siso.json", "--ts", "1", "extra"},
       2,
       R"re(error: unexpected argument "extra", command line, maglev c2d)re"},
      {{"hinfsyn", "@plant.json", "--nmeas", "1", "--ncon", "1", "--tol", "0"},
       2,
       R"re(error: 0 is not in \[1e-12, 0\.5\], command line, --tol)re"},
      {{"hinfsyn", "@siso.json", "--nmeas", "1", "--ncon", "1"},
       2,
       R"re(error: the plant has 1 inputs, at least 2 are needed .*, .*ef_siso\.json)re"},
      {{"hinfsyn", "@plant.json", "--nmeas", "1", "--ncon", "2"},
       2,
       R"re(error: 2 is not in \[1, 1\] .*, command line, --ncon and .*ef_plant\.json)re"},
      {{"hinfsyn", "@plant.json", "--nmeas", "1", "--ncon", "1", "--gmax", "nan"},
       2,
       R"re(error: not a finite number "nan", command line, --gmax)re"},
      {{"hinfsyn", "@plant.json", "--nmeas", "x", "--ncon", "1"},
       2,
       R"re(error: not a whole number "x", command line, --nmeas)re"},
      {{"hinfnorm", "@siso.json", "--tol", "0"},
       2,
       R"re(error: 0 is not in \(0, 0\.1\], command line, --tol)re"},
      {{"care", "@care.json", "--repeat", "0"},
       2,
       R"re(error: 0 is not in \[1, 1000000\], command line, --repeat)re"},
      {{"run", "--seconds", "0"},
       2,
       R"re(error: 0 is not in \[0\.001, 3600\], command line, --seconds)re"},
      {{"run", "--priority", "100"},
       2,
       R"re(error: 100 is not in \[0, 99\], command line, --priority)re"},
      {{"c2d", "@siso.json", "--ts", "1", "--method", "cubic"},
       2,
       R"re(error: unknown value "cubic" \(one of zoh\|foh\|tustin\), command line, --method)re"},
      {{"lsim", "@siso.json", "--input", "x.csv", "--method", "tustin"},
       2,
       R"re(error: unknown value "tustin" \(one of zoh\|foh\), command line, --method)re"},
      // never a 309-digit number; echoed values capped
      {{"c2d", "@siso.json", "--ts", digits309},
       2,
       R"re(error: number out of range "9{40}\.\.\. \(309 bytes\)", command line, --ts)re"},
      {{"c2d", "@siso.json", "--ts", "-" + digits309},
       2,
       R"re(error: number out of range "-9{39}\.\.\. \(310 bytes\)", command line, --ts)re"},
      {{"c2d", "@long_key.json", "--ts", "1"},
       2,
       R"re(error: unknown key "k{80}\.\.\. \(10000 bytes\)" in a system, .*ef_long_key\.json)re"},
      {{"lsim", "@siso.json", "--input", "@bad_header.csv"},
       2,
       R"re(error: wrong header "x{80}\.\.\. \(5000 bytes\)" \(expected "t,u1"\), .*ef_bad_header\.csv line 1)re"},
      // what first, then where
      {{"c2d", "@nan.json", "--ts", "1"},
       2,
       R"re(error: invalid JSON: parse error .*, .*ef_nan\.json)re"},
      {{"freqresp", "@siso.json", "--w", "1,,2"},
       2,
       R"re(error: not a number "", command line, --w item 2)re"},
      {{"c2d", data("lti/cli/non_numeric.json"), "--ts", "1"},
       2,
       R"re(error: expected a number, .*non_numeric\.json key [ABCD]\[\d+\]\[\d+\])re"},
      {{"care", data("lti/cli/siso2.json")}, 2, R"re(error: unknown key .*, .*siso2\.json)re"},
      // duplicate keys, in every JSON input
      {{"c2d", "@dup.json", "--ts", "1"},
       2,
       R"re(error: duplicate key "A" in a JSON object, .*ef_dup\.json)re"},
      {{"care", "@dup_care.json"},
       2,
       R"re(error: duplicate key "Q" in a JSON object, .*ef_dup_care\.json)re"},
      {{"hinfnorm", "@dup.json"},
       2,
       R"re(error: duplicate key "A" in a JSON object, .*ef_dup\.json)re"},
      // a result that overflowed is exit 3 naming it, never null
      {{"freqresp", "@huge.json", "--w", "1"},
       3,
       R"re(error: the response overflows at w = 1 rad/s \(frequency 1\), entry H\[0\]\[0\], .*ef_huge\.json)re"},
      // a Ts that would lose the result's accuracy is refused
      {{"c2d", "@siso.json", "--ts", "1e20"},
       2,
       R"re(error: Ts too large for this system: \|\|A\|\|_1\*Ts = 1e\+20 exceeds 4\.5e\+07, .*, hold_matrices, .*ef_siso\.json)re"},
  };
  return table;
}

std::string shown(const std::vector<std::string>& args) {
  std::string s = "maglev";
  for (const auto& a : args) s += " " + (a.size() > 60 ? a.substr(0, 60) + "..." : a);
  return s;
}

TEST(ErrorForm, EveryClassOfBadInputGivesOneLineWhatThenWhere) {
  for (const Row& row : rows()) {
    std::vector<std::string> args;
    for (const auto& a : row.args) args.push_back(a.rfind('@', 0) == 0 ? file_for(a.substr(1)) : a);
    const auto r = run_maglev(args);
    SCOPED_TRACE(shown(row.args));
    EXPECT_EQ(r.signal, 0);
    EXPECT_EQ(r.exit_code, row.code) << r.err;
    EXPECT_EQ(r.out, "");
    ASSERT_FALSE(r.err.empty());
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "not one line: " << r.err;
    const std::string line = r.err.substr(0, r.err.size() - 1);
    EXPECT_TRUE(std::regex_match(line, std::regex(row.pattern))) << line;
    EXPECT_LE(line.size(), 400u) << "an echoed value is not capped";
  }
}

// A UTF-8 byte-order mark (spreadsheets write one) and blank lines at the end are accepted by
// the CSV reader; the result equals that of the plain file.
TEST(ErrorForm, CsvWithByteOrderMarkAndTrailingBlankLineIsAccepted) {
  const std::string sys = file_for("siso.json");
  const std::string plain = temp_file("ef_plain.csv", "t,u1\n0,1\n0.5,1\n1,1\n");
  const std::string bom = temp_file("ef_bom.csv", "\xEF\xBB\xBFt,u1\n0,1\n0.5,1\n1,1\n\n\r\n");
  const auto a = run_maglev({"lsim", sys, "--input", plain});
  const auto b = run_maglev({"lsim", sys, "--input", bom});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(a.out, b.out);
  // an empty line between rows is still refused, naming the line
  const std::string middle = temp_file("ef_middle.csv", "t,u1\n0,1\n\n1,1\n");
  const auto c = run_maglev({"lsim", sys, "--input", middle});
  EXPECT_EQ(c.exit_code, 2);
  EXPECT_NE(c.err.find("empty line, "), std::string::npos) << c.err;
}

}  // namespace
