// The axis models of eq. 1–3 and the admissible K_a·K_s ranges.
#include "manipulator/model.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/errors.h"
#include "manipulator/admissible_range.h"

namespace maglev::manipulator {
namespace {

// Roots from the quadratic formula and matrix eigenvalues agree to rounding of O(1e2) numbers.
constexpr double kRootTol = 1e-9;

TEST(Model, OpenLoopPolesOfEveryAxisSolveTheCharacteristicPolynomial) {
  const ManipulatorModel m;
  // x analytic: s² − 6.4 s − 523 = 0 → s = 3.2 ± √(3.2² + 523) = 3.2 ± 23.0920 (PAPER.md; the
  // issue's +26.3 and −19.9 rad/s).
  const auto px = open_loop_poles(m.axes[rt::kX]);
  EXPECT_NEAR(px[0].real(), 3.2 + std::sqrt(3.2 * 3.2 + 523.0), kRootTol);
  EXPECT_NEAR(px[1].real(), 3.2 - std::sqrt(3.2 * 3.2 + 523.0), kRootTol);
  EXPECT_NEAR(px[0].real(), 26.3, 0.05);
  EXPECT_NEAR(px[1].real(), -19.9, 0.05);
  for (int i = 0; i < kAxes; ++i) {
    const auto& ax = m.axes[static_cast<std::size_t>(i)];
    const auto p = open_loop_poles(ax);
    for (const auto& s : p) {
      EXPECT_NEAR(std::abs(lti::evaluate_polynomial(axis_denominator(ax), s)), 0.0,
                  1e-9 * std::abs(ax.k_m))
          << axis_name(i);
    }
    // Vieta: sum = −a1, product = a0.
    EXPECT_NEAR((p[0] + p[1]).real(), -ax.c_m, kRootTol);
    EXPECT_NEAR((p[0] * p[1]).real(), ax.k_m, kRootTol * std::abs(ax.k_m));
    // Eigenvalues of A_p of eq. 3 are the same poles.
    const Eigen::VectorXcd ev = axis_plant(ax).A().eigenvalues();
    const double ev_max = std::max(ev(0).real(), ev(1).real());
    EXPECT_NEAR(ev_max, p[0].real(), 1e-9 * std::abs(p[0]));
    if (is_planar(i)) {
      EXPECT_GT(p[0].real(), 0.0) << axis_name(i) << " is open-loop unstable";
      EXPECT_EQ(p[0].imag(), 0.0);
    } else {
      // Levitation: stable, lightly damped (ζ = a1 / (2√a0) < 0.1).
      EXPECT_LT(p[0].real(), 0.0);
      EXPECT_LT(ax.c_m / (2.0 * std::sqrt(ax.k_m)), 0.1) << axis_name(i);
    }
  }
  // y: s² − 5.1 s − 534.5; θ: s² − 3.3 s − 366.8 (analytic).
  EXPECT_NEAR(open_loop_poles(m.axes[rt::kY])[0].real(), 2.55 + std::sqrt(2.55 * 2.55 + 534.5),
              kRootTol);
  EXPECT_NEAR(open_loop_poles(m.axes[rt::kTheta])[1].real(), 1.65 - std::sqrt(1.65 * 1.65 + 366.8),
              kRootTol);
}

TEST(Model, AxisPlantIsEquationThreeInSensorUnits) {
  const ManipulatorModel m;
  const auto p = axis_plant(m.axes[rt::kX]);
  EXPECT_DOUBLE_EQ(p.A()(1, 0), 523.0);
  EXPECT_DOUBLE_EQ(p.A()(1, 1), 6.4);
  EXPECT_DOUBLE_EQ(p.B()(1, 0), 2.2 * 800.0);
  AxisModel bad = m.axes[0];
  bad.k_a = 0.0;
  EXPECT_THROW(axis_plant(bad), InvalidInput);
  EXPECT_THROW(published_hinf(rt::kZ), InvalidInput);
}

TEST(AdmissibleRange, StableGainSetOfAnAnalyticFamily) {
  // s³ + 2s² + s + g: Routh gives 2·1 > g, so stable for 0 < g < 2 exactly.
  const auto set = stable_gain_set(lti::Polynomial{{1, 2, 1, 0}}, lti::Polynomial{{1}}, 1e-3, 1e3);
  ASSERT_EQ(set.size(), 1u);
  EXPECT_DOUBLE_EQ(set[0].lo, 1e-3);  // stable from the low end of the search
  EXPECT_NEAR(set[0].hi, 2.0, 1e-12);
}

// The PID's stable set without a derivative filter has the closed form of the Routh condition
// (a1 + g kd)(a0 + g kp) > g ki, a quadratic in g; the 2 kHz filter moves it by < 0.2 %.
TEST(AdmissibleRange, PidLowerBoundMatchesTheRouthQuadratic) {
  const ManipulatorModel m;
  const AxisModel& x = m.axes[rt::kX];
  const double kp = 5.0, ki = 100.0, kd = 0.04;
  // 0.2 g² − 152.92 g + 3347.2 = 0 → larger root.
  const double qa = kd * kp, qb = x.c_m * kp + x.k_m * kd - ki, qc = x.c_m * x.k_m;
  const double g_star = (-qb + std::sqrt(qb * qb - 4 * qa * qc)) / (2 * qa);
  // Unfiltered PID: num = kd s² + kp s + ki, den = s.
  const auto set =
      stable_gain_set(lti::multiply_polynomials(axis_denominator(x), lti::Polynomial{{1, 0}}),
                      lti::Polynomial{{kd, kp, ki}});
  ASSERT_EQ(set.size(), 1u);
  EXPECT_NEAR(set[0].lo, g_star, 1e-9 * g_star);
  EXPECT_TRUE(std::isinf(set[0].hi));
}

TEST(AdmissibleRange, ReproducesSystemMdRanges) {
  const ManipulatorModel m;
  const ControllerConfig c;
  const AdmissibleRanges r = admissible_ranges(m, c);
  const auto lo = [&](int a) { return r.axes[static_cast<std::size_t>(a)].pid_g.at(0).lo; };
  const auto hi = [&](int a) { return r.axes[static_cast<std::size_t>(a)].hinf_g.at(0).hi; };
  // Octave 9 + control 4, continuous loops, bisection of all(real(pole(feedback(L,1))) < 0)
  // over 50 halvings (tests/data/manipulator/octave_admissible_bounds.m):
  //   PID (Table 1, derivative filtered at 2 kHz): x 740.84, y 714.19, θ 372.19
  //   eq. 16 in the loop of eq. 9:                 x 4256.69, y 3934.31, θ 2340.79
  //   eq. 16 with the opposite sign (x):           3402.00
  constexpr double kOctavePrinted = 0.005 + 1e-9;  // printed with two decimals
  EXPECT_NEAR(lo(rt::kX), 740.84, kOctavePrinted);
  EXPECT_NEAR(lo(rt::kY), 714.19, kOctavePrinted);
  EXPECT_NEAR(lo(rt::kTheta), 372.19, kOctavePrinted);
  EXPECT_NEAR(hi(rt::kX), 4256.69, kOctavePrinted);
  EXPECT_NEAR(hi(rt::kY), 3934.31, kOctavePrinted);
  EXPECT_NEAR(hi(rt::kTheta), 2340.79, kOctavePrinted);
  ASSERT_FALSE(r.axes[rt::kX].hinf_g_amplifying.empty());
  EXPECT_NEAR(r.axes[rt::kX].hinf_g_amplifying.back().hi, 3402.00, kOctavePrinted);
  // SYSTEM.md's rounded numbers (743, 718, 374; 4254, 3925, 2337; 3395) come from sampled
  // loops at 10 kHz (Octave: zoh plant + Tustin controller gives 744.8, 718.0, 374.2 and
  // 4253.5, 3932.1, 2340.1); the exact continuous boundaries are within 0.6 % of them.
  constexpr double kSampledVsContinuous = 6e-3;
  EXPECT_NEAR(lo(rt::kX) / 743.0, 1.0, kSampledVsContinuous);
  EXPECT_NEAR(lo(rt::kY) / 718.0, 1.0, kSampledVsContinuous);
  EXPECT_NEAR(lo(rt::kTheta) / 374.0, 1.0, kSampledVsContinuous);
  EXPECT_NEAR(hi(rt::kX) / 4254.0, 1.0, kSampledVsContinuous);
  EXPECT_NEAR(hi(rt::kY) / 3925.0, 1.0, kSampledVsContinuous);
  EXPECT_NEAR(hi(rt::kTheta) / 2337.0, 1.0, kSampledVsContinuous);
  // K_a·K_s: ≈[342, 1869] on x ∩ y and ≈[17, 105] on θ (SYSTEM.md), exactly
  // [714.19/2.1, 3934.31/2.1] and [372.19/22.2, 2340.79/22.2].
  ASSERT_EQ(r.ka_ks_xy.size(), 1u);
  EXPECT_NEAR(r.ka_ks_xy[0].lo, 714.19 / 2.1, kOctavePrinted);
  EXPECT_NEAR(r.ka_ks_xy[0].hi, 3934.31 / 2.1, kOctavePrinted);
  EXPECT_NEAR(r.ka_ks_xy[0].lo / 342.0, 1.0, kSampledVsContinuous);
  EXPECT_NEAR(r.ka_ks_xy[0].hi / 1869.0, 1.0, kSampledVsContinuous);
  ASSERT_EQ(r.ka_ks_theta.size(), 1u);
  EXPECT_NEAR(r.ka_ks_theta[0].lo, 372.19 / 22.2, kOctavePrinted);
  EXPECT_NEAR(r.ka_ks_theta[0].hi, 2340.79 / 22.2, kOctavePrinted);
  // Geometric middles ≈800 and ≈42 (SYSTEM.md): the defaults sit there.
  EXPECT_NEAR(geometric_middle(r.ka_ks_xy[0]) / 800.0, 1.0, 0.01);
  EXPECT_NEAR(geometric_middle(r.ka_ks_theta[0]) / 42.0, 1.0, 0.01);
  // The levitation axes with the designed PIDs are stable at their default K_a·K_s.
  for (int a : {int(rt::kZ), int(rt::kPsi), int(rt::kPhi)}) {
    const auto& ar = r.axes[static_cast<std::size_t>(a)];
    ASSERT_FALSE(ar.ka_ks.empty());
    const double kaks = m.axes[static_cast<std::size_t>(a)].ka_ks();
    bool inside = false;
    for (const auto& i : ar.ka_ks) inside = inside || i.contains(kaks);
    EXPECT_TRUE(inside) << axis_name(a);
  }
}

// Just inside each boundary the closed loop is stable, just outside it is not: checked on the
// roots (an independent computation from the Routh test that found the boundary).
TEST(AdmissibleRange, ClosedLoopsStableExactlyOverTheRange) {
  const ManipulatorModel m;
  const ControllerConfig c;
  const AdmissibleRanges r = admissible_ranges(m, c);
  constexpr double kStep = 1e-6;  // relative step across a boundary; roots move by O(1e-6)
  auto max_real = [](const lti::Polynomial& p) {
    return lti::polynomial_roots(p).real().maxCoeff();
  };
  for (int a : {int(rt::kX), int(rt::kY), int(rt::kTheta)}) {
    const auto& ar = r.axes[static_cast<std::size_t>(a)];
    const AxisModel& ax = m.axes[static_cast<std::size_t>(a)];
    const lti::TransferFunction pid =
        pid_transfer_function(c.pid.axes[static_cast<std::size_t>(a)]);
    const lti::TransferFunction k = published_hinf(a);
    const double glo = ar.pid_g.at(0).lo, ghi = ar.hinf_g.at(0).hi;
    EXPECT_LT(max_real(pid_loop_polynomial(pid, glo * (1 + kStep), ax.c_m, ax.k_m)), 0.0);
    EXPECT_GT(max_real(pid_loop_polynomial(pid, glo * (1 - kStep), ax.c_m, ax.k_m)), 0.0);
    EXPECT_LT(max_real(hinf_loop_polynomial(k, ghi * (1 - kStep), 90, 0.9)), 0.0);
    EXPECT_GT(max_real(hinf_loop_polynomial(k, ghi * (1 + kStep), 90, 0.9)), 0.0);
    // Inside the admissible interval both loops are stable everywhere (a 200-point sweep).
    const GainInterval gi = ar.g.at(0);
    for (int j = 1; j < 200; ++j) {
      const double g = gi.lo * std::pow(gi.hi / gi.lo, j / 200.0);
      EXPECT_TRUE(lti::is_hurwitz(pid_loop_polynomial(pid, g, ax.c_m, ax.k_m)));
      EXPECT_TRUE(lti::is_hurwitz(hinf_loop_polynomial(k, g, 90, 0.9)));
    }
  }
}

// SYSTEM.md: with u_h = K(q_p − q_m) (attenuating), |S(0)| ≈ 0.66 at g ≈ 1760; the opposite
// sign gives ≈ 2.1.
TEST(HinfSign, DcSensitivityOfTheErrorLoop) {
  const lti::TransferFunction k = published_hinf(rt::kX);
  const double g = 2.2 * 800.0;
  EXPECT_NEAR(std::abs(hinf_loop_dc_sensitivity(k, g, 90, HinfSign::kAttenuating)), 0.66, 0.005);
  EXPECT_NEAR(std::abs(hinf_loop_dc_sensitivity(k, g, 90, HinfSign::kAmplifying)), 2.1, 0.05);
  // Eq. 16's DC gain ≈ 2.4 (SYSTEM.md): 50e9/21e9.
  EXPECT_NEAR(lti::dc_gain(k)(0, 0), 2.38, 0.01);
}

}  // namespace
}  // namespace maglev::manipulator
