// `maglev hinfnorm SYS.json [--tol T] [--repeat N]` as INTERFACES.md specifies it.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "app/test/run_program.h"

namespace maglev::test {
namespace {

const std::string kData = std::string(MAGLEV_TEST_DATA) + "/hinfnorm/";

void expect_usage_error(const ProgramResult& r) {
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.signal, 0);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "more than one line: " << r.err;
}

TEST(HinfnormVerb, PrintsNormFrequencyStableAndTiming) {
  // SLICOT AB13DD example (tests/data/hinfnorm/README.md): 500000.0001 at 1.414213562 rad/s.
  const auto r = run_maglev({"hinfnorm", kData + "slicot_ab13dd_ab13cd/sys.json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j.at("norm").get<double>(), 500000.0001, 1e-6 * 500000.0001);
  EXPECT_NEAR(j.at("frequency").get<double>(), 1.414213562, 1e-8);
  EXPECT_TRUE(j.at("stable").get<bool>());
  EXPECT_EQ(j.at("timing").at("repeats").get<int>(), 1);
  EXPECT_GE(j.at("timing").at("median_s").get<double>(), 0.0);
  EXPECT_EQ(j.size(), 4u);
}

TEST(HinfnormVerb, RepeatAndTolerance) {
  const auto r =
      run_maglev({"hinfnorm", kData + "octave_tests/sys.json", "--repeat", "5", "--tol", "1e-3"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("timing").at("repeats").get<int>(), 5);
  // tol 1e-3 brackets the published 2.71430360030797 within 0.1 % from below.
  const double v = j.at("norm").get<double>();
  EXPECT_LE(v, 2.71430360030797 * (1 + 1e-12));
  EXPECT_GE(v * (1 + 1e-3), 2.71430360030797);
}

TEST(HinfnormVerb, PeakAtInfinityIsWrittenAs1e308) {
  // s/(s + 1): supremum 1 as ω → ∞ (analytic).
  const auto r = run_maglev({"hinfnorm", kData + "highpass_peak_at_infinity.json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("norm").get<double>(), 1.0);
  EXPECT_EQ(j.at("frequency").get<double>(), 1e308);
}

TEST(HinfnormVerb, UnstableSystemReportsStableFalse) {
  // 1/(s − 1): peak gain 1 at ω = 0, unstable (analytic).
  const std::string f =
      temp_file("unstable.json", R"({"A": [[1]], "B": [[1]], "C": [[1]], "D": [[0]], "Ts": 0})");
  const auto r = run_maglev({"hinfnorm", f});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j.at("norm").get<double>(), 1.0, 1e-6);
  EXPECT_FALSE(j.at("stable").get<bool>());
  // A pole on the axis: 1/s, norm +Inf written as 1e308.
  const std::string g =
      temp_file("integrator.json", R"({"A": [[0]], "B": [[1]], "C": [[1]], "D": [[0]]})");
  const auto ri = run_maglev({"hinfnorm", g});
  ASSERT_EQ(ri.exit_code, 0) << ri.err;
  EXPECT_EQ(nlohmann::json::parse(ri.out).at("norm").get<double>(), 1e308);
}

TEST(HinfnormVerb, InvalidInputExitsTwo) {
  const std::string sys = kData + "octave_tests/sys.json";
  expect_usage_error(run_maglev({"hinfnorm", sys, "--tol", "0"}));
  expect_usage_error(run_maglev({"hinfnorm", sys, "--tol", "0.2"}));
  expect_usage_error(run_maglev({"hinfnorm", sys, "--tol", "-1"}));
  expect_usage_error(run_maglev({"hinfnorm", sys, "--tol", "nan"}));
  expect_usage_error(run_maglev({"hinfnorm", sys, "--tol", "abc"}));
  expect_usage_error(run_maglev({"hinfnorm", sys, "--repeat", "0"}));
  expect_usage_error(run_maglev({"hinfnorm", sys, "--frobnicate"}));
  expect_usage_error(run_maglev({"hinfnorm"}));
  expect_usage_error(run_maglev({"hinfnorm", "/nonexistent/sys.json"}));
  expect_usage_error(run_maglev({"hinfnorm", temp_file("bad.json", "{\"A\": [[1, 2]]")}));
  expect_usage_error(run_maglev(
      {"hinfnorm",
       temp_file("shape.json", R"({"A": [[1, 2]], "B": [[1]], "C": [[1]], "D": [[0]]})")}));
  expect_usage_error(run_maglev(
      {"hinfnorm",
       temp_file("nan.json", R"({"A": [[-1]], "B": [[1]], "C": [[1]], "D": [[1e999]]})")}));
}

}  // namespace
}  // namespace maglev::test
