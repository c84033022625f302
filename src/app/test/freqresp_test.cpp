// `maglev freqresp` run as a user would (INTERFACES.md): results, and one test per error.
#include <gtest/gtest.h>

#include "app/test/lti_cli_support.h"
#include "core/json_io.h"

namespace maglev::app::test {
namespace {

TEST(FreqrespCli, FirstOrderLagAnalytic) {
  // siso2: G(s) = 1/(s + 1) (the mode −3 is uncontrollable): G(0) = 1, G(j) = (1 − j)/2
  const ProgramRun r = run_maglev({"freqresp", lti_data("cli/siso2.json"), "--w", "0,1,10"});
  ASSERT_EQ(r.code, 0) << r.err;
  const Json j = parse_json(r.out, "stdout");
  ASSERT_EQ(j["w"].size(), 3u);
  EXPECT_EQ(j["w"][2].get<double>(), 10.0);
  ASSERT_EQ(j["H"].size(), 3u);
  EXPECT_NEAR(j["H"][0][0][0][0].get<double>(), 1.0, 1e-15);
  EXPECT_NEAR(j["H"][0][0][0][1].get<double>(), 0.0, 1e-15);
  EXPECT_NEAR(j["H"][1][0][0][0].get<double>(), 0.5, 1e-15);
  EXPECT_NEAR(j["H"][1][0][0][1].get<double>(), -0.5, 1e-15);
  EXPECT_NEAR(j["H"][2][0][0][0].get<double>(), 1.0 / 101, 1e-15);
  EXPECT_NEAR(j["H"][2][0][0][1].get<double>(), -10.0 / 101, 1e-15);
}

TEST(FreqrespCli, MimoShapeIsFrequencyRowsColumnsReIm) {
  // mimo2x3: 3 outputs, 2 inputs. At ω = 0: G(0) = D − C A⁻¹ B = [[1, 1], [0, 0.5], [2, 0]]
  const ProgramRun r = run_maglev({"freqresp", lti_data("cli/mimo2x3.json"), "--w", "0,2"});
  ASSERT_EQ(r.code, 0) << r.err;
  const Json j = parse_json(r.out, "stdout");
  ASSERT_EQ(j["H"].size(), 2u);
  ASSERT_EQ(j["H"][0].size(), 3u);
  ASSERT_EQ(j["H"][0][0].size(), 2u);
  ASSERT_EQ(j["H"][0][0][0].size(), 2u);
  const double expected[3][2] = {{1, 1}, {0, 0.5}, {2, 0}};
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 2; ++k)
      EXPECT_NEAR(j["H"][0][i][k][0].get<double>(), expected[i][k], 1e-15) << i << k;
}

TEST(FreqrespCli, MatchesOctaveOnTwentyStates) {
  const Json j = read_json_file(lti_data("octave/mimo20.freqresp.json"));
  const std::string sysfile = ::testing::TempDir() + "/freqresp_mimo20.json";
  { std::ofstream(sysfile) << dump_json(j["system"]); }
  std::string wlist;
  for (std::size_t k = 0; k < j["w"].size(); ++k)
    wlist.append(k ? "," : "").append(dump_json(j["w"][k], -1));
  const ProgramRun r = run_maglev({"freqresp", sysfile, "--w", wlist});
  ASSERT_EQ(r.code, 0) << r.err;
  const Json out = parse_json(r.out, "stdout");
  for (std::size_t k = 0; k < j["w"].size(); ++k) {
    double diff = 0, size = 0;
    for (std::size_t i = 0; i < j["H_re"][k].size(); ++i)
      for (std::size_t c = 0; c < j["H_re"][k][i].size(); ++c) {
        const double re = j["H_re"][k][i][c].get<double>(), im = j["H_im"][k][i][c].get<double>();
        diff = std::max(diff, std::hypot(out["H"][k][i][c][0].get<double>() - re,
                                         out["H"][k][i][c][1].get<double>() - im));
        size = std::max(size, std::hypot(re, im));
      }
    EXPECT_LT(diff, 1e-8 * size) << "frequency " << k;  // 1e-8 relative
  }
  std::remove(sysfile.c_str());
}

TEST(FreqrespCli, AtAPoleTheEntryIsWrittenAs1e308) {
  // discrete.json: 1/(z − 0.5) has no pole on the circle; an integrator 1/s at ω = 0 does
  const std::string f = ::testing::TempDir() + "/freqresp_integrator.json";
  { std::ofstream(f) << R"({"A": [[0]], "B": [[1]], "C": [[1]], "D": [[0]]})"; }
  const ProgramRun r = run_maglev({"freqresp", f, "--w", "0"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("1e+308"), std::string::npos) << r.out;
  std::remove(f.c_str());
}

TEST(FreqrespCli, Help) {
  const ProgramRun r = run_maglev({"freqresp", "--help"});
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("--w"), std::string::npos);
}

TEST(FreqrespCliErrors, BadFrequencyList) {
  const std::string f = lti_data("cli/siso2.json");
  expect_invalid(run_maglev({"freqresp", f, "--w", "1,,2"}), "not a number", "--w item 2");
  expect_invalid(run_maglev({"freqresp", f, "--w", "1,abc"}), "not a number", "--w item 2");
  expect_invalid(run_maglev({"freqresp", f, "--w", "nan"}), "not a finite number", "--w");
  expect_invalid(run_maglev({"freqresp", f, "--w", "1e400"}), "out of range", "--w");
  expect_invalid(run_maglev({"freqresp", f, "--w", ""}), "not a number", "--w");
  expect_invalid(run_maglev({"freqresp", f}), "--w", "command line");
}

TEST(FreqrespCliErrors, BadSystemFiles) {
  expect_invalid(run_maglev({"freqresp", lti_data("cli/no_such.json"), "--w", "1"}),
                 "cannot read file", "no_such.json");
  expect_invalid(run_maglev({"freqresp", lti_data("cli/syntax_error.json"), "--w", "1"}),
                 "invalid JSON", "syntax_error.json");
  expect_invalid(run_maglev({"freqresp", lti_data("cli/not_a_system.json"), "--w", "1"}),
                 "must be a JSON object", "not_a_system.json");
  expect_invalid(run_maglev({"freqresp", lti_data("cli/wrong_shape.json"), "--w", "1"}),
                 "B has 3 rows", "wrong_shape.json");
  expect_invalid(run_maglev({"freqresp", lti_data("cli/infinite_entry.json"), "--w", "1"}),
                 "number overflow", "infinite_entry.json");
  expect_invalid(run_maglev({"freqresp", lti_data("cli/deep.json"), "--w", "1"}), "deeper than",
                 "deep.json");
}

TEST(FreqrespCliErrors, UnknownOption) {
  expect_invalid(run_maglev({"freqresp", lti_data("cli/siso2.json"), "--w", "1", "--x"}), "--x",
                 "command line");
}

}  // namespace
}  // namespace maglev::app::test
