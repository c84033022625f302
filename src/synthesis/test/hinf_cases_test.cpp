// The published H∞ synthesis cases (tests/data/hinfsyn, copied from ../shared/cases with their
// sources in each meta.json): the optimum γ to 1e-4 relative, and the certificate computed
// independently of the synthesis (closed-loop poles, closed-loop H∞ norm by two methods).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "synthesis/test/hinf_certificate_support.h"

namespace maglev::synthesis::test {
namespace {

// The bar: γ within 1e-4 (relative) of the published optimum.
constexpr double kGammaRelTol = 1e-4;
// γ_opt = 0 (degenerate) cases: the γ reported must be zero to this absolute accuracy.
constexpr double kZeroGamma = 1e-9;
// The independent H∞ norm is computed to 1e-8; the closed loop must not exceed γ by more.
constexpr double kNormSlack = 1e-7;
// A 400-point grid can only under-estimate the peak: it must stay below γ as well. Observed on
// the Skogestad mixsyn case: the grid exceeds norms::hinf_norm's certified upper end by a few
// 1e-7 (reported in the hinfsyn report); 1e-5 still catches any real excess.
constexpr double kGridSlack = 1e-5;

std::vector<std::string> case_names() {
  std::vector<std::string> v;
  for (const auto& e : std::filesystem::directory_iterator(data_dir("hinfsyn")))
    if (e.is_directory()) v.push_back(e.path().filename().string());
  std::sort(v.begin(), v.end());
  return v;
}

class HinfCase : public ::testing::TestWithParam<std::string> {};

TEST_P(HinfCase, OptimumAndIndependentCertificate) {
  const std::string dir = data_dir("hinfsyn/" + GetParam());
  const Json meta = read_json_file(dir + "/meta.json");
  const GeneralizedPlant P(lti::read_system_file(dir + "/P.json"), meta["nmeas"].get<int>(),
                           meta["ncon"].get<int>());
  const HinfResult r = hinf_synthesis(P);
  if (meta["gamma_opt"].is_null()) {
    // The one refused case: python-control issue 367, D21 = 0.
    EXPECT_EQ(r.status, Status::kAssumptionViolated) << r.message;
    EXPECT_EQ(r.assumption, HinfAssumption::kD21Rank) << r.message;
    EXPECT_NE(r.message.find("D21"), std::string::npos) << r.message;
    return;
  }
  ASSERT_EQ(r.status, Status::kSolved) << r.message;
  const double g0 = meta["gamma_opt"].get<double>();
  if (g0 == 0.0) {
    EXPECT_LE(r.gamma, kZeroGamma);
    EXPECT_TRUE(r.degenerate);
  } else {
    // g0: meta.json's gamma_opt with its source (the DC motor: 4.463187663 from
    // RobustAndOptimalControl.jl test/test_high_precision_hinf.jl, computed in extended
    // precision there).
    EXPECT_NEAR(r.gamma, g0, kGammaRelTol * g0) << r.message;
    EXPECT_GE(r.gamma, g0 * (1.0 - 1e-8)) << "below the published optimum";
  }
  EXPECT_EQ(r.K.Ts(), P.Ts());
  const IndependentCertificate c = independent_certificate(P, r.K);
  EXPECT_TRUE(c.stable) << "max pole " << c.max_pole;
  const double bound = std::max(r.gamma, kZeroGamma);
  // norms::hinf_norm's value, or, where it is above γ, the same peak re-evaluated in extended
  // precision (hinf_certificate_support.h): the DC motor's closed loop (poles −2e-7 … −3e6) makes
  // σ̄ in double wrong in the 5th digit at 1e-6 rad/s.
  EXPECT_LE(std::min(c.norm, c.norm_extended), bound * (1.0 + kNormSlack))
      << "closed-loop norm above gamma: " << c.norm << " at " << c.norm_frequency
      << " rad/s (extended precision there: " << c.norm_extended << ")";
  EXPECT_LE(std::min(c.grid_peak, c.grid_peak_extended), bound * (1.0 + kGridSlack))
      << c.grid_peak << " at " << c.grid_peak_frequency
      << " rad/s (extended precision there: " << c.grid_peak_extended << ")";
  // The result's own certificate agrees with the independent one.
  EXPECT_TRUE(r.closed_loop_stable);
  EXPECT_NEAR(r.closed_loop_norm, c.norm, 1e-6 * std::max(c.norm, 1e-12));
  // X, Y ⪰ 0 and ρ(XY) < γ² at the returned γ (degenerate: X = Y = 0 allowed).
  if (r.X.size() > 0 && !r.degenerate) {
    const double xmin = Eigen::SelfAdjointEigenSolver<Matrix>(r.X).eigenvalues().minCoeff();
    const double ymin = Eigen::SelfAdjointEigenSolver<Matrix>(r.Y).eigenvalues().minCoeff();
    EXPECT_GE(xmin, -1e-8 * std::max(1.0, r.X.norm()));
    EXPECT_GE(ymin, -1e-8 * std::max(1.0, r.Y.norm()));
    const double rho = (r.X * r.Y).eigenvalues().cwiseAbs().maxCoeff();
    EXPECT_LT(rho, r.gamma * r.gamma);
  }
}

INSTANTIATE_TEST_SUITE_P(Published, HinfCase, ::testing::ValuesIn(case_names()),
                         [](const auto& p) { return p.param; });

}  // namespace
}  // namespace maglev::synthesis::test
