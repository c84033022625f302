// `maglev c2d` run as a user would (INTERFACES.md): results, and one test per documented error.
#include <gtest/gtest.h>

#include "app/test/lti_cli_support.h"
#include "core/json_io.h"
#include "lti/discretize.h"
#include "lti/frequency_response.h"
#include "lti/system_json.h"

namespace maglev::app::test {
namespace {

using lti::DiscretizationMethod;

TEST(C2dCli, PrintsTheLibraryResultExactly) {
  const std::string file = lti_data("cli/siso2.json");
  const lti::StateSpace sys = lti::read_system_file(file);
  struct Case {
    std::vector<std::string> extra;
    DiscretizationMethod m;
    double w0;
  };
  const std::vector<Case> cases = {
      {{}, DiscretizationMethod::kZoh, 0},
      {{"--method", "foh"}, DiscretizationMethod::kFoh, 0},
      {{"--method", "tustin"}, DiscretizationMethod::kTustin, 0},
      {{"--method", "tustin", "--prewarp", "5"}, DiscretizationMethod::kTustin, 5}};
  for (const Case& c : cases) {
    ProgramRun r;
    if (c.extra.empty())
      r = run_maglev({"c2d", file, "--ts", "0.1"});
    else if (c.extra.size() == 2)
      r = run_maglev({"c2d", file, "--ts", "0.1", c.extra[0], c.extra[1]});
    else
      r = run_maglev({"c2d", file, "--ts", "0.1", c.extra[0], c.extra[1], c.extra[2], c.extra[3]});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err, "");
    const lti::StateSpace printed = lti::system_from_json(parse_json(r.out, "stdout"), "stdout");
    const lti::StateSpace expected = lti::c2d(sys, 0.1, c.m, c.w0);
    // the printed numbers read back exactly (shortest round-trip representation)
    EXPECT_EQ(printed.A(), expected.A());
    EXPECT_EQ(printed.B(), expected.B());
    EXPECT_EQ(printed.C(), expected.C());
    EXPECT_EQ(printed.D(), expected.D());
    EXPECT_EQ(printed.Ts(), 0.1);
  }
}

TEST(C2dCli, MatchesOctaveOnTwentyStates) {
  // the Octave case of src/lti/test/octave_reference_test.cpp, through the program
  const Json j = read_json_file(lti_data("octave/mimo20.c2d.json"));
  const std::string dir = ::testing::TempDir();
  const std::string sysfile = dir + "/c2d_mimo20.json";
  { std::ofstream(sysfile) << dump_json(j["system"]); }
  const ProgramRun r = run_maglev({"c2d", sysfile, "--ts", "0.02"});
  ASSERT_EQ(r.code, 0) << r.err;
  const lti::StateSpace ours = lti::system_from_json(parse_json(r.out, "stdout"), "stdout");
  const lti::StateSpace octave = lti::system_from_json(j["results"][0]["system"], "octave zoh");
  const Vector w = lti::log_frequency_grid(0.05, 150, 40);
  const auto h1 = lti::frequency_response(ours, w), h2 = lti::frequency_response(octave, w);
  for (std::size_t k = 0; k < h1.size(); ++k)  // 1e-8 relative
    EXPECT_LT((h1[k] - h2[k]).cwiseAbs().maxCoeff(), 1e-8 * h2[k].cwiseAbs().maxCoeff());
  std::remove(sysfile.c_str());
}

TEST(C2dCli, Help) {
  const ProgramRun r = run_maglev({"c2d", "--help"});
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("--ts"), std::string::npos);
  EXPECT_NE(r.out.find("--prewarp"), std::string::npos);
}

// --- one test per documented error (INTERFACES.md, "Exit codes and errors") ---

TEST(C2dCliErrors, MissingFile) {
  expect_invalid(run_maglev({"c2d", lti_data("cli/no_such_file.json"), "--ts", "0.1"}),
                 "cannot read file", "no_such_file.json");
}

TEST(C2dCliErrors, InvalidJson) {
  expect_invalid(run_maglev({"c2d", lti_data("cli/syntax_error.json"), "--ts", "0.1"}),
                 "invalid JSON", "syntax_error.json");
  expect_invalid(run_maglev({"c2d", lti_data("cli/empty.json"), "--ts", "0.1"}), "invalid JSON",
                 "empty.json");
}

TEST(C2dCliErrors, JsonThatIsNotASystem) {
  expect_invalid(run_maglev({"c2d", lti_data("cli/not_a_system.json"), "--ts", "0.1"}),
                 "must be a JSON object", "not_a_system.json");
  expect_invalid(run_maglev({"c2d", lti_data("cli/missing_key.json"), "--ts", "0.1"}),
                 "missing key \"D\"", "missing_key.json");
  expect_invalid(run_maglev({"c2d", lti_data("cli/unknown_key.json"), "--ts", "0.1"}),
                 "unknown key \"E\"", "unknown_key.json");
  expect_invalid(run_maglev({"c2d", lti_data("cli/non_numeric.json"), "--ts", "0.1"}),
                 "expected a number", "non_numeric.json");
}

TEST(C2dCliErrors, WrongShapes) {
  expect_invalid(run_maglev({"c2d", lti_data("cli/wrong_shape.json"), "--ts", "0.1"}),
                 "B has 3 rows", "wrong_shape.json");
}

TEST(C2dCliErrors, InfiniteEntry) {
  expect_invalid(run_maglev({"c2d", lti_data("cli/infinite_entry.json"), "--ts", "0.1"}),
                 "number overflow", "infinite_entry.json");
}

TEST(C2dCliErrors, AbsurdlyDeepJson) {
  expect_invalid(run_maglev({"c2d", lti_data("cli/deep.json"), "--ts", "0.1"}), "deeper than",
                 "deep.json");
}

TEST(C2dCliErrors, NumbersOutOfRange) {
  const std::string f = lti_data("cli/siso2.json");
  expect_invalid(run_maglev({"c2d", f, "--ts", "0"}), "--ts", "command line");
  expect_invalid(run_maglev({"c2d", f, "--ts", "-0.1"}), "--ts", "command line");
  expect_invalid(run_maglev({"c2d", f, "--ts", "nan"}), "not a finite number", "--ts");
  expect_invalid(run_maglev({"c2d", f, "--ts", "inf"}), "not a finite number", "--ts");
  expect_invalid(run_maglev({"c2d", f, "--ts", "1e999"}), "out of range", "--ts");
  expect_invalid(run_maglev({"c2d", f, "--ts", "0.1x"}), "not a number", "--ts");
  // prewarp at/above Nyquist pi/T = 31.4 rad/s
  expect_invalid(run_maglev({"c2d", f, "--ts", "0.1", "--method", "tustin", "--prewarp", "40"}),
                 "Nyquist", "siso2.json");
  expect_invalid(run_maglev({"c2d", f, "--ts", "0.1", "--method", "tustin", "--prewarp", "-1"}),
                 "--prewarp", "command line");
  expect_invalid(run_maglev({"c2d", lti_data("cli/negative_ts.json"), "--ts", "0.1"}), "Ts",
                 "negative_ts.json");
}

TEST(C2dCliErrors, PrewarpWithoutTustin) {
  expect_invalid(run_maglev({"c2d", lti_data("cli/siso2.json"), "--ts", "0.1", "--prewarp", "5"}),
                 "tustin only", "command line");
}

TEST(C2dCliErrors, AlreadyDiscrete) {
  expect_invalid(run_maglev({"c2d", lti_data("cli/discrete.json"), "--ts", "0.1"}),
                 "already discrete", "discrete.json");
}

TEST(C2dCliErrors, TustinSingular) {
  expect_invalid(run_maglev({"c2d", lti_data("cli/pole_at_2_over_T.json"), "--ts", "0.1",
                             "--method", "tustin"}),
                 "singular", "pole_at_2_over_T.json");
}

TEST(C2dCliErrors, UnknownOptionMethodOrMissingArgument) {
  const std::string f = lti_data("cli/siso2.json");
  expect_invalid(run_maglev({"c2d", f, "--ts", "0.1", "--bogus"}), "--bogus", "command line");
  expect_invalid(run_maglev({"c2d", f, "--ts", "0.1", "--method", "matched"}), "matched",
                 "command line");
  expect_invalid(run_maglev({"c2d", f}), "--ts", "command line");
  expect_invalid(run_maglev({"c2d", "--ts", "0.1"}), "SYS.json", "command line");
}

}  // namespace
}  // namespace maglev::app::test

namespace maglev::app::test {
namespace {

// A system of `n` states, all zero (valid, but large), written to a temporary file.
std::string large_system_file(int n, const std::string& name) {
  const std::string f = ::testing::TempDir() + "/" + name;
  std::ofstream out(f);
  std::string zero_row = "[";
  for (int j = 0; j < n; ++j) zero_row.append(j ? ",0" : "0");
  zero_row.append("]");
  out << "{\"A\": [";
  for (int i = 0; i < n; ++i) out << (i ? "," : "") << zero_row;
  out << "], \"B\": [";
  for (int i = 0; i < n; ++i) out << (i ? ",[0]" : "[0]");
  out << "], \"C\": [" << zero_row << "], \"D\": [[0]]}";
  return f;
}

TEST(C2dCliErrors, SystemTooLargeToFinishIsRefused) {
  // 1501 states: the block exponential of order 1501 would take minutes (counts as a hang)
  const std::string f = large_system_file(1501, "c2d_large.json");
  expect_invalid(run_maglev({"c2d", f, "--ts", "0.1"}), "too large", "c2d_large.json");
  expect_invalid(run_maglev({"freqresp", f, "--w", "1"}), "too large", "c2d_large.json");
  std::remove(f.c_str());
}

}  // namespace
}  // namespace maglev::app::test
