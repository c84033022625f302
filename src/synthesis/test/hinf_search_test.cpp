// The γ-iteration's root-finding indicator and the public helpers it relies on: the coupling
// indicator γ²/ρ(XY) − 1 is nearly linear next to a coupling-bound optimum (so that secant steps
// converge fast from either side) and, in γ², far above it, norms::eigenvalues, and
// the batch σ̄ readings against their single-frequency versions.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/errors.h"
#include "norms/eigenvalues.h"
#include "norms/hinf_norm.h"
#include "synthesis/closed_loop_certificate.h"
#include "synthesis/hinf_gamma_feasibility.h"
#include "synthesis/hinf_normalization.h"
#include "synthesis/hinf_synthesis.h"
#include "test_support/hinf_plants.h"

namespace maglev::synthesis::test {
namespace {

TEST(GammaSearch, CouplingIndicatorIsNearlyLinearNextToTheOptimum) {
  // random4s of the benchmark (4 states, stable): its optimum is set by ρ(XY) = γ², the
  // tests below it fail by coupling (kCoupling).
  const GeneralizedPlant P = test_support::random_plant(4, -0.5, 11).plant;
  const HinfResult r = hinf_synthesis(P);
  ASSERT_EQ(r.status, Status::kSolved) << r.message;
  const NormalizedPlant N = normalize_plant(P);
  const GammaTest below = test_gamma(N.plant, r.gamma_infeasible * 0.97);
  ASSERT_EQ(below.failure, GammaFailure::kCoupling) << below.message;
  const GammaTest above = test_gamma(N.plant, r.gamma * 1.1);
  ASSERT_TRUE(above.feasible());
  // Signs and definition: positive where ρ(XY) < γ², equal to 1/(ρ/γ²) − 1.
  const double fl = indicator(below, GammaFailure::kCoupling);
  const double fh = indicator(above, GammaFailure::kCoupling);
  EXPECT_LT(fl, 0.0);
  EXPECT_GT(fh, 0.0);
  EXPECT_DOUBLE_EQ(fh, 1.0 / above.coupling - 1.0);
  // One secant step across a bracket from 3 % below the optimum to 10 % above lands within
  // 0.4 % of it, in log γ and in γ² (the search's variable) alike (measured 0.21 % and 0.08 %;
  // with the indicator −log(ρ/γ²) in log γ, 1.0 %: that one is convex in log γ and kept regula
  // falsi one-sided).
  const double tl = std::log(below.gamma), th = std::log(above.gamma);
  const double root_log = std::exp(tl + (th - tl) * (-fl) / (fh - fl));
  EXPECT_NEAR(root_log, r.gamma, 4e-3 * r.gamma);
  const double sl = below.gamma * below.gamma, sh = above.gamma * above.gamma;
  const double root_sq = std::sqrt(sl + (sh - sl) * (-fl) / (fh - fl));
  EXPECT_NEAR(root_sq, r.gamma, 4e-3 * r.gamma);
}

TEST(GammaSearch, CouplingRootExtrapolatedInGammaSquaredFromFarAboveFallsJustBelow) {
  // The search's second estimate while lo fails by an X or Y condition: the coupling root
  // extrapolated from two feasible tests far above the optimum. ρ(XY) grows as γ falls
  // (X and Y grow, Zhou–Doyle–Glover §16.9), so the secant in γ² of γ²/ρ − 1 (exact for a
  // constant ρ) lands below the optimum, and close to it (random4s, from 5 and 1.7 times the
  // optimum: measured 2.2 % below, so the next test brackets the root); the secant in log γ of
  // the same indicator, convex there, lands above it (measured 55 %: one-sided steps from above).
  const GeneralizedPlant P = test_support::random_plant(4, -0.5, 11).plant;
  const HinfResult r = hinf_synthesis(P);
  ASSERT_EQ(r.status, Status::kSolved) << r.message;
  const NormalizedPlant N = normalize_plant(P);
  const GammaTest far = test_gamma(N.plant, 5.0 * r.gamma);
  const GammaTest near = test_gamma(N.plant, 1.7 * r.gamma);
  ASSERT_TRUE(far.feasible() && near.feasible());
  const double f1 = indicator(far, GammaFailure::kCoupling);
  const double f2 = indicator(near, GammaFailure::kCoupling);
  const double s1 = far.gamma * far.gamma, s2 = near.gamma * near.gamma;
  const double root_sq = std::sqrt(s2 - f2 * (s2 - s1) / (f2 - f1));
  EXPECT_LT(root_sq, r.gamma_infeasible);
  EXPECT_GT(root_sq, 0.95 * r.gamma);
  const double t1 = std::log(far.gamma), t2 = std::log(near.gamma);
  const double root_log = std::exp(t2 - f2 * (t2 - t1) / (f2 - f1));
  EXPECT_GT(root_log, 1.2 * r.gamma);
}

// The certified interval [gamma_infeasible, gamma] of a result, each end shown by what the result
// names (invariants): the controller returned is certified at gamma on the original plant
// (certify_closed_loop: stable, ‖F_l(P, K)‖∞ < gamma by the level test), and the feasibility
// test of the normalised plant fails at gamma_infeasible with the condition named. The plants:
// a chain (coupling-bound optimum), a stable and an unstable random plant and a mixed-sensitivity
// one, 4 to 9 states (test_support/hinf_plants.h).
TEST(GammaSearch, CertifiedIntervalEndsAreShownAsNamed) {
  for (const test_support::NamedPlant& p :
       {test_support::mass_spring_chain(2), test_support::random_plant(4, -0.5, 11),
        test_support::random_plant(8, 0.3, 12), test_support::mixed_sensitivity_chain(4)}) {
    SCOPED_TRACE(p.name);
    const HinfResult r = hinf_synthesis(p.plant);
    ASSERT_EQ(r.status, Status::kSolved) << r.message;
    ASSERT_FALSE(r.degenerate);
    EXPECT_LT(r.gamma_infeasible, r.gamma);
    // Default tol 1e-4 and no certificate failure on these plants: the interval is that narrow.
    EXPECT_LE(r.gamma, r.gamma_infeasible * (1.0 + 1e-4));
    const ClosedLoopCertificate c = certify_closed_loop(p.plant, r.K, r.gamma);
    EXPECT_TRUE(c.certified()) << c.level_message;
    EXPECT_FALSE(r.gamma_certified_by.empty());
    const GammaTest t = test_gamma(normalize_plant(p.plant).plant, r.gamma_infeasible);
    EXPECT_FALSE(t.feasible()) << t.message;
    EXPECT_EQ(std::string(to_string(t.failure)), r.gamma_infeasible_by);
  }
}

TEST(NormsHelpers, EigenvaluesOfAKnownMatrix) {
  // Companion matrix of (s + 1)(s + 2)(s² + 2s + 5): eigenvalues −1, −2, −1 ± 2j.
  // (s + 1)(s + 2) = s² + 3s + 2; times s² + 2s + 5: s⁴ + 5s³ + 13s² + 19s + 10.
  Matrix A = Matrix::Zero(4, 4);
  A.row(0) << -5.0, -13.0, -19.0, -10.0;
  A(1, 0) = A(2, 1) = A(3, 2) = 1.0;
  const auto ev = norms::eigenvalues(A);
  ASSERT_TRUE(ev.has_value());
  std::vector<Complex> want{{-1.0, 0.0}, {-2.0, 0.0}, {-1.0, 2.0}, {-1.0, -2.0}};
  for (const Complex w : want) {
    double best = 1e300;
    for (Eigen::Index i = 0; i < ev->size(); ++i) best = std::min(best, std::abs((*ev)(i)-w));
    EXPECT_LT(best, 1e-12) << w;  // a companion matrix of a well-separated quartic: ~10ε
  }
  EXPECT_THROW(norms::eigenvalues(Matrix::Zero(2, 3)), InvalidInput);
}

TEST(NormsHelpers, BatchReadingsMatchTheSingleFrequencyOnes) {
  const GeneralizedPlant P = test_support::mass_spring_chain(5).plant;  // 10 states, lightly damped
  const lti::StateSpace& G = P.system();
  const std::vector<double> w{0.0, 0.1, 0.5, 1.0, 1.3, 2.0, 10.0};
  const std::vector<double> plain = norms::sigma_max_at(G, w);
  const std::vector<double> refined = norms::sigma_max_refined_at(G, w);
  ASSERT_EQ(plain.size(), w.size());
  ASSERT_EQ(refined.size(), w.size());
  for (std::size_t k = 0; k < w.size(); ++k) {
    const double dense = norms::sigma_max_refined_at(G, w[k]);
    // Well-conditioned (‖A‖ ≈ 4, poles ≥ 0.1 away from the axis points): agreement to ~1e-12.
    EXPECT_NEAR(refined[k], dense, 1e-12 * dense) << w[k];
    EXPECT_NEAR(plain[k], dense, 1e-10 * dense) << w[k];
  }
}

}  // namespace
}  // namespace maglev::synthesis::test
