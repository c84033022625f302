// The simulator against a closed loop built independently from lti pieces and run by lti::lsim.
//
// Everything linear that the simulator models is switched on: the stiffness, damping and
// force-gain errors, the cross-coupling between all six axes, the current amplifier's lag and
// the one sample of computation delay. What is nonlinear (noise, ADC, gap dependence,
// saturation, strings) is off. The loop is then
//
//   y = K_s q,   u[k] = K(z) (K_s p[k] − y[k]),   v[k] = u[k − 1] (delay),
//   x(t_{k+1}) = e^{A Ts} x(t_k) + ∫ e^{As} ds B_u v[k]           (zoh of the true plant)
//
// assembled here with lti::c2d (zoh), lti::series, lti::append and lti::feedback from the
// parameters of SimConfig and the model — not from TruePlant's matrices — and simulated with
// lti::lsim from the reference K_s p(t_k) recorded by the simulator. The controller is a 6×6
// discrete state space (PID with filtered derivative per axis, tustin) run by the project's
// allocation-free rt::DiscreteFilter inside the simulator.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>

#include "lti/discretize.h"
#include "lti/interconnect.h"
#include "lti/simulate.h"
#include "realtime/discrete_filter.h"
#include "sim/closed_loop.h"
#include "test_support/paper_model.h"

namespace maglev::sim {
namespace {

using testing::paper_model;

/// The continuous PID kp + ki/s + kd s/(τ s + 1) of one axis as a state space with states
/// [∫e, derivative filter]: u = ki x1 − (kd/τ) x2 + (kp + kd/τ) e.
lti::StateSpace pid_ss(double kp, double ki, double kd, double tau) {
  Matrix A(2, 2), B(2, 1), C(1, 2), D(1, 1);
  A << 0, 0, 0, -1.0 / tau;
  B << 1, 1.0 / tau;
  C << ki, -kd / tau;
  D << kp + kd / tau;
  return {A, B, C, D};
}

/// u = K(z)(K_s p − y) with a MIMO discrete K run by rt::DiscreteFilter.
class StateSpaceController final : public rt::Controller {
 public:
  StateSpaceController(const lti::StateSpace& K, std::array<double, rt::kAxes> ks)
      : ks_(ks), ts_(K.Ts()) {
    filter_.configure(K);
  }
  rt::StepStatus step(const rt::AxisVector& y, const rt::Reference& ref,
                      rt::AxisVector& u) noexcept override {
    for (std::size_t i = 0; i < rt::kAxes; ++i) e_[i] = ks_[i] * ref.position[i] - y[i];
    filter_.step(e_, u);
    return rt::StepStatus::kOk;
  }
  void reset() noexcept override { filter_.reset(); }
  void report_overrun() noexcept override {}
  rt::TripReason trip_reason() const noexcept override { return rt::TripReason::kNone; }
  double sample_time() const noexcept override { return ts_; }

 private:
  rt::DiscreteFilter filter_;
  std::array<double, rt::kAxes> ks_;
  rt::AxisVector e_{};
  double ts_;
};

/// The true plant of true_plant.h written out from its parameters: x = [q; q̇; i],
/// q̈ = −(1+ε_K) a0 q − (1+ε_C) a1 q̇ + (1+ε_B) b_i (i_i + ε_x Σ_{j≠i} i_j),
/// τ i̇ = K_a u − i; output y = K_s q.
lti::StateSpace true_plant_ss(const DesignModel& m, const SimConfig& c) {
  constexpr int n = rt::kAxes;
  const double tau = 1.0 / (2.0 * std::numbers::pi * c.amplifier_bandwidth_hz);
  Matrix A = Matrix::Zero(3 * n, 3 * n), B = Matrix::Zero(3 * n, n), C = Matrix::Zero(n, 3 * n);
  for (int i = 0; i < n; ++i) {
    const AxisModel& a = m[static_cast<std::size_t>(i)];
    A(i, n + i) = 1.0;
    A(n + i, i) = -(1.0 + c.stiffness_error) * a.a0;
    A(n + i, n + i) = -(1.0 + c.damping_error) * a.a1;
    for (int j = 0; j < n; ++j)
      A(n + i, 2 * n + j) = (1.0 + c.force_gain_error) * a.b * (i == j ? 1.0 : c.cross_coupling);
    A(2 * n + i, 2 * n + i) = -1.0 / tau;
    B(2 * n + i, i) = a.ka / tau;
    C(i, i) = a.ks;
  }
  return {A, B, C, Matrix::Zero(n, n)};
}

TEST(ClosedLoopVsLsim, SimulatorEqualsTheLinearLoopSimulatedByLsim) {
  const DesignModel m = paper_model();
  const double Ts = 1e-4;
  SimConfig c = testing::ideal_sim();  // noise, ADC, gap dependence, saturation off
  c.stiffness_error = 0.10;            // ... but every linear modelling error on
  c.damping_error = 0.10;
  c.force_gain_error = -0.10;
  c.cross_coupling = 0.02;
  c.amplifier_bandwidth_hz = 2000;
  c.substeps = 1;
  c.computation_delay_samples = 1;

  // Table 1 on x, y, θ; light PIDs on the levitation axes (as sim/test/test_model.h).
  const double tau = 1.0 / (2.0 * std::numbers::pi * 2000.0);
  const double gains[6][3] = {{5.0, 100.0, 0.04}, {5.0, 100.0, 0.04}, {1.0, 10.0, 0.01},
                              {1.0, 10.0, 0.01},  {1.0, 10.0, 0.01},  {6.8, 100.0, 0.055}};
  lti::StateSpace Kc = pid_ss(gains[0][0], gains[0][1], gains[0][2], tau);
  for (int i = 1; i < 6; ++i)
    Kc = lti::append(Kc, pid_ss(gains[i][0], gains[i][1], gains[i][2], tau));
  const lti::StateSpace K = lti::c2d(Kc, Ts, lti::DiscretizationMethod::kTustin);

  SimulatedManipulator machine(m, c, DisturbanceConfig{}, Ts);
  StateSpaceController ctrl(K, testing::sensor_gains(m));
  RunSpec spec;
  spec.path.omega_rad_s = 2 * std::numbers::pi;
  spec.duration_s = 0.6;  // the ramp-in (0.25 s), then more than a quarter period
  spec.transient_s = 0.0;
  spec.record_every = 1;
  const RunResult r = run_closed_loop(ctrl, machine, spec);
  ASSERT_FALSE(r.tripped);
  const Eigen::Index N = r.rows();
  ASSERT_EQ(N, 6000);

  // The loop from r_s = K_s p to y, built from lti pieces.
  const lti::StateSpace Pd = lti::c2d(true_plant_ss(m, c), Ts, lti::DiscretizationMethod::kZoh);
  const lti::StateSpace delay(Matrix::Zero(6, 6), Matrix::Identity(6, 6), Matrix::Identity(6, 6),
                              Matrix::Zero(6, 6), Ts);
  const lti::StateSpace loop = lti::series(lti::series(K, delay), Pd);  // r_s − y → y
  const lti::StateSpace T = lti::feedback(loop);                        // r_s → y

  Vector t(N);
  Matrix R = Matrix::Zero(N, 6);
  const double ks_x = m[0].ks, ks_y = m[1].ks;
  for (Eigen::Index k = 0; k < N; ++k) {
    const double* row = r.trace.data() + k * kTraceColumns;
    t[k] = row[kTime];
    R(k, 0) = ks_x * row[kRefX];
    R(k, 1) = ks_y * row[kRefY];
  }
  const lti::SimulationResult ls = lti::lsim(T, t, R);

  // Tolerance: both sides are exact discretizations in double precision; they differ by the
  // realisation (factored per-axis map vs an 18-state expm, scaled vs given controller
  // coordinates) and by rounding accumulated over 6000 steps. Seen: 1e-14 of the radius. 1e-11
  // leaves a factor 1e3 for other compilers and flags; a 1 % error in the coupling alone gives
  // 1e-3 of the radius.
  constexpr double kRelTol = 1e-11;
  const double scale = spec.path.radius_m;
  const int cols[6] = {kPosX, kPosY, kPosZ, kPosPsi, kPosPhi, kPosTheta};
  double worst = 0;
  for (Eigen::Index k = 0; k < N; ++k) {
    const double* row = r.trace.data() + k * kTraceColumns;
    for (int a = 0; a < 6; ++a) {
      const double q_lsim = ls.y(k, a) / m[static_cast<std::size_t>(a)].ks;
      worst = std::max(worst, std::abs(row[cols[a]] - q_lsim));
    }
  }
  EXPECT_LT(worst, kRelTol * scale) << "max |q_sim − q_lsim| over all axes and samples";
  // The comparison is not vacuous: the loop moved, and the coupling moved the other axes.
  const double* last = r.trace.data() + (N - 1) * kTraceColumns;
  EXPECT_GT(std::abs(last[kPosX]) + std::abs(last[kPosY]), 0.1 * scale);
  EXPECT_GT(std::abs(last[kPosZ]), 1e-3 * 1e-9);
}

}  // namespace
}  // namespace maglev::sim
