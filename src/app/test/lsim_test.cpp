// `maglev lsim` run as a user would (INTERFACES.md): results, and one test per documented error.
#include <gtest/gtest.h>

#include <cmath>

#include "app/test/lti_cli_support.h"
#include "core/json_io.h"
#include "core/number_text.h"
#include "lti/signal_csv.h"
#include "lti/system_json.h"

namespace maglev::app::test {
namespace {

lti::SampledSignal parse_output(const std::string& text, Eigen::Index p) {
  return lti::parse_signal_csv(text, "stdout", "y", p);
}

TEST(LsimCli, FirstOrderLagStepResponseAnalytic) {
  // siso2 is G = 1/(s + 1) seen from x1 (x2 is never excited): with the input held at 1 on
  // [0, 0.3) and x0 = 0, y(t) = 1 − e^{−t} at t = 0.1, 0.2, 0.3; then y decays as y(0.3)·e^{−0.1}
  const ProgramRun r =
      run_maglev({"lsim", lti_data("cli/siso2.json"), "--input", lti_data("cli/u_step.csv")});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("t,y1\n", 0), 0u);
  const lti::SampledSignal y = parse_output(r.out, 1);
  ASSERT_EQ(y.t.size(), 5);
  EXPECT_EQ(y.t(3), 0.3);  // the input's t, printed back exactly
  for (int k = 0; k <= 3; ++k) EXPECT_NEAR(y.values(k, 0), 1 - std::exp(-0.1 * k), 1e-15) << k;
  EXPECT_NEAR(y.values(4, 0), (1 - std::exp(-0.3)) * std::exp(-0.1), 1e-15);
}

TEST(LsimCli, InitialStateAndFoh) {
  // x0 = (1, 1), u = 0 over the first samples would give y = x1(t) = e^{−t} + (e^{−t} − e^{−3t})
  // (ẋ1 = −x1 + 2x2, x2 = e^{−3t}); with the step input we check against linearity instead:
  // y(x0, u) = y(x0, 0) + y(0, u) is exact up to rounding
  const std::string f = lti_data("cli/siso2.json"), u = lti_data("cli/u_step.csv");
  for (const std::string method : {"zoh", "foh"}) {
    const ProgramRun both =
        run_maglev({"lsim", f, "--input", u, "--x0", "1,1", "--method", method});
    const ProgramRun only_u = run_maglev({"lsim", f, "--input", u, "--method", method});
    ASSERT_EQ(both.code, 0) << both.err;
    ASSERT_EQ(only_u.code, 0) << only_u.err;
    const lti::SampledSignal yb = parse_output(both.out, 1), yu = parse_output(only_u.out, 1);
    EXPECT_NEAR(yb.values(0, 0), 1.0, 1e-15);  // y(0) = C x0
    for (int k = 0; k < 5; ++k) {
      const double t = 0.1 * k;
      const double free = std::exp(-t) + (std::exp(-t) - std::exp(-3 * t));
      EXPECT_NEAR(yb.values(k, 0) - yu.values(k, 0), free, 1e-14) << method << k;
    }
  }
}

TEST(LsimCli, MatchesOctaveOnTwentyStates) {
  const Json j = read_json_file(lti_data("octave/mimo20.lsim.json"));
  const std::string dir = ::testing::TempDir();
  const std::string sysfile = dir + "/lsim_mimo20.json", ufile = dir + "/lsim_mimo20_u.csv";
  { std::ofstream(sysfile) << dump_json(j["system"]); }
  const Matrix U = matrix_from_json(j["u"], "u");
  const Vector t = vector_from_json(j["t"], "t"), x0 = vector_from_json(j["x0"], "x0");
  { std::ofstream(ufile) << lti::signal_csv(t, U, "u"); }
  std::string x0list;
  for (Eigen::Index k = 0; k < x0.size(); ++k)
    x0list.append(k ? "," : "").append(shortest_text(x0(k)));
  for (const std::string method : {"zoh", "foh"}) {
    const ProgramRun r =
        run_maglev({"lsim", sysfile, "--input", ufile, "--x0", x0list, "--method", method});
    ASSERT_EQ(r.code, 0) << r.err;
    const lti::SampledSignal y = parse_output(r.out, 2);
    const Matrix expected = matrix_from_json(j["y_" + method], "y");
    ASSERT_EQ(y.values.rows(), expected.rows());
    for (Eigen::Index i = 0; i < 2; ++i)  // 1e-8 relative
      EXPECT_LT((y.values.col(i) - expected.col(i)).cwiseAbs().maxCoeff(),
                1e-8 * expected.col(i).cwiseAbs().maxCoeff())
          << method << " output " << i;
  }
  std::remove(sysfile.c_str());
  std::remove(ufile.c_str());
}

TEST(LsimCli, DiscreteSystemAndCrlf) {
  // discrete.json: x[k+1] = 0.5 x[k] + u[k], y = x; u = 1: y = 0, 1, 1.5
  const ProgramRun r =
      run_maglev({"lsim", lti_data("cli/discrete.json"), "--input", lti_data("cli/u_crlf.csv")});
  ASSERT_EQ(r.code, 0) << r.err;
  const lti::SampledSignal y = parse_output(r.out, 1);
  ASSERT_EQ(y.values.rows(), 2);
  EXPECT_EQ(y.values(0, 0), 0.0);
  EXPECT_EQ(y.values(1, 0), 1.0);
}

TEST(LsimCli, Help) {
  const ProgramRun r = run_maglev({"lsim", "--help"});
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("--input"), std::string::npos);
  EXPECT_NE(r.out.find("--x0"), std::string::npos);
}

// --- one test per documented error ---

TEST(LsimCliErrors, CsvWrongHeader) {
  expect_invalid(run_maglev({"lsim", lti_data("cli/siso2.json"), "--input",
                             lti_data("cli/u_wrong_header.csv")}),
                 "wrong header", "u_wrong_header.csv line 1");
  // a CSV for two inputs given to a one-input system
  expect_invalid(
      run_maglev({"lsim", lti_data("cli/siso2.json"), "--input", lti_data("cli/u_two_inputs.csv")}),
      "wrong header \"t,u1,u2\" (expected \"t,u1\")", "u_two_inputs.csv line 1");
}

TEST(LsimCliErrors, CsvRaggedRow) {
  expect_invalid(
      run_maglev({"lsim", lti_data("cli/siso2.json"), "--input", lti_data("cli/u_ragged.csv")}),
      "row has 1 fields, expected 2", "u_ragged.csv line 3");
}

TEST(LsimCliErrors, CsvNonUniformOrDecreasingTime) {
  expect_invalid(
      run_maglev({"lsim", lti_data("cli/siso2.json"), "--input", lti_data("cli/u_nonuniform.csv")}),
      "uniform", "u_nonuniform.csv line 4 column 1");
  expect_invalid(
      run_maglev({"lsim", lti_data("cli/siso2.json"), "--input", lti_data("cli/u_decreasing.csv")}),
      "strictly increasing", "u_decreasing.csv line 4 column 1");
}

TEST(LsimCliErrors, CsvNonNumericNanOrOutOfRangeCell) {
  const std::string f = lti_data("cli/siso2.json");
  expect_invalid(run_maglev({"lsim", f, "--input", lti_data("cli/u_not_a_number.csv")}),
                 "not a number \"one\"", "u_not_a_number.csv line 3 column 2");
  expect_invalid(run_maglev({"lsim", f, "--input", lti_data("cli/u_nan.csv")}),
                 "not a finite number", "u_nan.csv line 3 column 2");
  expect_invalid(run_maglev({"lsim", f, "--input", lti_data("cli/u_out_of_range.csv")}),
                 "out of range", "u_out_of_range.csv line 3 column 2");
}

TEST(LsimCliErrors, CsvEmptyOrWithoutRowsOrWithEmptyLine) {
  const std::string f = lti_data("cli/siso2.json");
  expect_invalid(run_maglev({"lsim", f, "--input", lti_data("cli/u_empty.csv")}), "empty file",
                 "u_empty.csv");
  expect_invalid(run_maglev({"lsim", f, "--input", lti_data("cli/u_header_only.csv")}),
                 "no data rows", "u_header_only.csv");
  expect_invalid(run_maglev({"lsim", f, "--input", lti_data("cli/u_empty_line.csv")}), "empty line",
                 "u_empty_line.csv line 3");
  expect_invalid(run_maglev({"lsim", f, "--input", lti_data("cli/no_such.csv")}),
                 "cannot read file", "no_such.csv");
}

TEST(LsimCliErrors, AbsurdlyLongCsv) {
  // a file beyond the 64 MiB limit is refused before it is parsed
  const std::string big = ::testing::TempDir() + "/lsim_big.csv";
  {
    std::ofstream out(big, std::ios::binary);
    out << "t,u1\n";
    const std::string row = "0,0\n";
    std::string block;
    for (int k = 0; k < (1 << 16); ++k) block += row;  // 256 KiB
    for (int k = 0; k < 257; ++k) out << block;        // > 64 MiB
  }
  expect_invalid(run_maglev({"lsim", lti_data("cli/siso2.json"), "--input", big}), "larger than",
                 "lsim_big.csv");
  std::remove(big.c_str());
}

TEST(LsimCliErrors, X0WrongLengthOrNotNumbers) {
  const std::string f = lti_data("cli/siso2.json"), u = lti_data("cli/u_step.csv");
  expect_invalid(run_maglev({"lsim", f, "--input", u, "--x0", "1"}),
                 "1 numbers for a system of 2 states", "--x0");
  expect_invalid(run_maglev({"lsim", f, "--input", u, "--x0", "1,2,3"}), "--x0", "command line");
  expect_invalid(run_maglev({"lsim", f, "--input", u, "--x0", "1,nan"}), "not a finite number",
                 "--x0");
}

TEST(LsimCliErrors, DiscreteStepMustEqualTsAndNoFoh) {
  const std::string d = lti_data("cli/discrete.json");
  expect_invalid(run_maglev({"lsim", d, "--input", lti_data("cli/u_step_0.01.csv")}),
                 "differs from the system's Ts", "u_step_0.01.csv");
  expect_invalid(run_maglev({"lsim", d, "--input", lti_data("cli/u_crlf.csv"), "--method", "foh"}),
                 "continuous systems only", "discrete.json");
}

TEST(LsimCliErrors, BadSystemFilesAndOptions) {
  const std::string u = lti_data("cli/u_step.csv");
  expect_invalid(run_maglev({"lsim", lti_data("cli/syntax_error.json"), "--input", u}),
                 "invalid JSON", "syntax_error.json");
  expect_invalid(run_maglev({"lsim", lti_data("cli/missing_key.json"), "--input", u}),
                 "missing key", "missing_key.json");
  expect_invalid(run_maglev({"lsim", lti_data("cli/wrong_shape.json"), "--input", u}),
                 "B has 3 rows", "wrong_shape.json");
  expect_invalid(run_maglev({"lsim", lti_data("cli/infinite_entry.json"), "--input", u}),
                 "number overflow", "infinite_entry.json");
  expect_invalid(
      run_maglev({"lsim", lti_data("cli/siso2.json"), "--input", u, "--method", "cubic"}), "cubic",
      "command line");
  expect_invalid(run_maglev({"lsim", lti_data("cli/siso2.json"), "--input", u, "--nope"}), "--nope",
                 "command line");
  expect_invalid(run_maglev({"lsim", lti_data("cli/siso2.json")}), "--input", "command line");
}

TEST(LsimCliErrors, UnstableOverflowIsNoSolution) {
  // ẋ = 1000 x over 1000 s: e^{1e6} overflows; the response is not printed (exit 3)
  const std::string f = ::testing::TempDir() + "/lsim_unstable.json",
                    u = ::testing::TempDir() + "/lsim_unstable.csv";
  { std::ofstream(f) << R"({"A": [[1000]], "B": [[1]], "C": [[1]], "D": [[0]]})"; }
  { std::ofstream(u) << "t,u1\n0,1\n500,1\n1000,1\n"; }
  const ProgramRun r = run_maglev({"lsim", f, "--input", u});
  EXPECT_FALSE(r.signaled);
  EXPECT_NE(r.code, 0);
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
  std::remove(f.c_str());
  std::remove(u.c_str());
}

}  // namespace
}  // namespace maglev::app::test
