#include "sim/true_plant.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

#include "core/errors.h"
#include "test_support/paper_model.h"

namespace maglev::sim {
namespace {

using testing::ideal_sim;
using testing::paper_model;

// Exact discretization: the free response of the x axis (no current) must equal the analytic
// solution q(t) = c1 e^{s1 t} + c2 e^{s2 t}, s1,2 roots of s² + a1 s + a0 (eq. 1 with K = a0,
// C = a1). Tolerance: Padé exponential is accurate to ~1e-15 relative per sub-step; 10^4
// sub-steps of an unstable mode (growth e^{≈26 t}) lose ≈ 1e4·eps → 1e-10 relative.
TEST(TruePlant, FreeResponseMatchesAnalyticSolution) {
  SimConfig c = ideal_sim();
  const DesignModel m = paper_model();
  const double Ts = 1e-4;
  TruePlant p(m, c, Ts);
  StateVector x = StateVector::Zero();
  x[rt::kX] = 1e-4;      // q(0)
  x[6 + rt::kX] = 2e-3;  // q̇(0)
  p.set_state(x);
  const double a1 = m[0].a1, a0 = m[0].a0;
  const double disc = std::sqrt(a1 * a1 / 4 - a0);  // real roots for x (a0 < 0)
  const double s1 = -a1 / 2 + disc, s2 = -a1 / 2 - disc;
  const double c1 = (x[6] - s2 * x[0]) / (s1 - s2), c2 = x[0] - c1;
  const rt::AxisVector zero{};
  const int n = 2000 * c.substeps;  // 0.2 s
  for (int k = 0; k < n; ++k) p.substep(zero, zero);
  const double t = n * p.substep_time();
  const double q = c1 * std::exp(s1 * t) + c2 * std::exp(s2 * t);
  const double qd = c1 * s1 * std::exp(s1 * t) + c2 * s2 * std::exp(s2 * t);
  constexpr double kRel = 1e-10;
  EXPECT_NEAR(p.position(rt::kX), q, kRel * std::abs(q));
  EXPECT_NEAR(p.velocity(rt::kX), qd, kRel * std::abs(qd));
}

// The amplifier lag alone: constant u from rest gives i(t) = K_a u (1 − e^{−t/τ}).
TEST(TruePlant, AmplifierLagMatchesAnalyticSolution) {
  SimConfig c = ideal_sim();
  c.amplifier_bandwidth_hz = 1500;
  TruePlant p(paper_model(), c, 1e-4);
  rt::AxisVector u{};
  u[2] = 0.7;
  const int n = 3 * c.substeps;
  for (int k = 0; k < n; ++k) p.substep(u, {});
  const double tau = 1.0 / (2 * std::numbers::pi * 1500), t = n * p.substep_time();
  EXPECT_NEAR(p.current(2), 0.08 * 0.7 * (1 - std::exp(-t / tau)), 1e-15);
}

// Forced response: the steady state of a stable axis (z) under a constant command is
// x_ss = −A⁻¹ B u, which the discrete map must leave invariant: x_ss = Φ x_ss + Γ u.
// Also the final value K_a u b / a0 of eq. 1 (analytic).
TEST(TruePlant, ConstantCommandSteadyStateIsInvariant) {
  SimConfig c = ideal_sim();
  const DesignModel m = paper_model();
  TruePlant p(m, c, 1e-4);
  rt::AxisVector u{};
  u[2] = 1.3;
  const double i_ss = 0.08 * 1.3, q_ss = m[2].b * i_ss / m[2].a0;
  StateVector x = StateVector::Zero();
  x[2] = q_ss;
  x[14] = i_ss;
  p.set_state(x);
  for (int k = 0; k < 1000; ++k) p.substep(u, {});
  EXPECT_NEAR(p.position(2), q_ss, 1e-12 * std::abs(q_ss));
  EXPECT_NEAR(p.velocity(2), 0.0, 1e-12);
  EXPECT_NEAR(p.current(2), i_ss, 1e-15);
}

// The extra-acceleration input enters q̈ with unit gain: a constant acceleration a on a free
// mass-like state over one sub-step gives Δq̇ ≈ a h (first order in h for the stiff axes).
TEST(TruePlant, ZohOfADoubleIntegratorIsExact) {
  Matrix A(2, 2), B(2, 1);
  A << 0, 1, 0, 0;
  B << 0, 1;
  const double h = 0.37;
  const Matrix PG = zoh_discretize(A, B, h);
  // Analytic: Φ = [1 h; 0 1], Γ = [h²/2; h].
  EXPECT_NEAR(PG(0, 0), 1, 1e-15);
  EXPECT_NEAR(PG(0, 1), h, 1e-15);
  EXPECT_NEAR(PG(1, 1), 1, 1e-15);
  EXPECT_NEAR(PG(0, 2), h * h / 2, 1e-15);
  EXPECT_NEAR(PG(1, 2), h, 1e-15);
}

// Gap nonlinearity: the series equals the closed form ½[(1 − δ)^-n + (1 + δ)^-n] − 1 to 1e-6
// relative over the working range |q| ≤ 1 mm (δ ≤ 0.2) for n = 1…4.
TEST(TruePlant, GapSeriesMatchesClosedForm) {
  const DesignModel m = paper_model();
  for (double n : {1.0, 2.0, 3.0, 4.0}) {
    SimConfig c = ideal_sim();
    c.gap_force_exponent = n;
    TruePlant p(m, c, 1e-4);
    for (double q : {-1e-3, -0.4e-3, 0.1e-3, 0.7e-3, 1e-3}) {
      StateVector x = StateVector::Zero();
      x[0] = q;
      x[12] = 0.5;  // current on x
      p.set_state(x);
      rt::AxisVector acc{};
      p.add_gap_acceleration(acc);
      const double d = q / c.gap_nominal_m;
      const double g = 0.5 * (std::pow(1 - d, -n) + std::pow(1 + d, -n)) - 1;
      const double expect = m[0].b * g * 0.5;
      EXPECT_NEAR(acc[0], expect, 1e-6 * std::abs(expect)) << "n=" << n << " q=" << q;
    }
  }
}

// Cross-coupling and the errors appear where the header says.
TEST(TruePlant, ContinuousMatricesFollowTheDocumentedStructure) {
  SimConfig c = ideal_sim();
  c.stiffness_error = 0.1;
  c.damping_error = -0.2;
  c.force_gain_error = -0.1;
  c.cross_coupling = 0.02;
  const DesignModel m = paper_model();
  TruePlant p(m, c, 1e-4);
  EXPECT_DOUBLE_EQ(p.A()(6, 0), -1.1 * m[0].a0);
  EXPECT_DOUBLE_EQ(p.A()(6, 6), -0.8 * m[0].a1);
  EXPECT_DOUBLE_EQ(p.A()(6, 12), 0.9 * m[0].b);
  EXPECT_DOUBLE_EQ(p.A()(6, 13), 0.9 * m[0].b * 0.02);
  EXPECT_DOUBLE_EQ(p.A()(7, 12), 0.9 * m[1].b * 0.02);
}

TEST(TruePlant, RefusesNonPositiveGains) {
  DesignModel m = paper_model();
  m[1].ka = 0;
  EXPECT_THROW(TruePlant(m, SimConfig{}, 1e-4), InvalidInput);
  EXPECT_THROW(TruePlant(paper_model(), SimConfig{}, 0.0), InvalidInput);
}

}  // namespace
}  // namespace maglev::sim

namespace maglev::sim {
namespace {

// The factored exact map equals the dense zero-order hold of the whole 18-state system
// (computed here from the continuous matrices) for coupled axes, a held command and a held
// extra acceleration. Tolerance: both are exact up to rounding of ~30 operations of O(1)
// quantities scaled by the state: 1e-12 relative to the largest entry.
TEST(TruePlant, FactoredMapEqualsDenseZeroOrderHold) {
  SimConfig c;
  c.cross_coupling = 0.03;
  const double Ts = 1e-4;
  TruePlant p(testing::paper_model(), c, Ts);
  Matrix B(kStates, 12);
  B << p.Bu(), p.Ba();
  const Matrix PG = zoh_discretize(p.A(), B, p.substep_time());
  StateVector x;
  for (int i = 0; i < kStates; ++i) x[i] = std::sin(1.0 + i) * (i < 12 ? 1e-4 : 0.3);
  p.set_state(x);
  rt::AxisVector u{}, acc{};
  Eigen::Matrix<double, 12, 1> w;
  for (int i = 0; i < 6; ++i) {
    u[static_cast<std::size_t>(i)] = 0.5 * std::cos(2.0 + i);
    acc[static_cast<std::size_t>(i)] = 0.01 * std::sin(3.0 * i);
    w[i] = u[static_cast<std::size_t>(i)];
    w[6 + i] = acc[static_cast<std::size_t>(i)];
  }
  StateVector dense = x;
  for (int k = 0; k < 3; ++k) {
    p.substep(u, acc);
    dense = (PG.leftCols(kStates) * dense + PG.rightCols(12) * w).eval();
  }
  for (int i = 0; i < kStates; ++i)
    EXPECT_NEAR(p.state()[i], dense[i], 1e-12 * dense.cwiseAbs().maxCoeff()) << "state " << i;
}

}  // namespace
}  // namespace maglev::sim
