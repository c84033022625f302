// Velocity estimators (realtime/velocity_estimator.h) on trajectories whose velocity, and whose
// estimator lag, are known in closed form.
#include "realtime/velocity_estimator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <unsupported/Eigen/MatrixFunctions>

#include "core/errors.h"

namespace maglev::rt {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kH = 1e-4;  // 10 kHz, the manipulator's default rate

TEST(FilteredDifference, RampVelocityIsExactAfterTheTransient) {
  // q = V·t: every raw difference is V, so v[k] = V − (V − v0)·a^k → V. With v0 = 0 (after
  // reset_to_next_measurement(0)) the first step gives (1 − a)·V … but with the bumpless start
  // the first raw difference is the assumed v0; choose v0 = V: exact from the first sample.
  const double v = 2e-3;  // 2 mm/s
  FilteredDifference fd;
  fd.configure(1000.0, kH);
  fd.reset_to_next_measurement(v);
  // rounding of (y − y_prev)/h: |y| ≤ 2e-6, so ~ε·|y|/h relative to v… about 1e-12 relative
  constexpr double kDifferenceTol = 1e-9;
  for (int k = 0; k < 1000; ++k) {
    const AxisEstimate e = fd.step(v * k * kH);
    ASSERT_NEAR(e.velocity, v, kDifferenceTol * v) << "k = " << k;
  }
  // from v0 = 0 the error decays as a^k exactly: v[k] = V·(1 − a^(k+1)) for k ≥ 0 counting the
  // first difference (which is 0 by the bumpless start) as k = 0: v[0] = 0, v[k] = V(1 − a^k).
  fd.reset_to_next_measurement(0.0);
  const double a = fd.pole();
  EXPECT_NEAR(a, std::exp(-2 * std::numbers::pi * 1000.0 * kH), kEps);
  for (int k = 0; k < 50; ++k) {
    const AxisEstimate e = fd.step(v * k * kH);
    ASSERT_NEAR(e.velocity, v * (1.0 - std::pow(a, k)), kDifferenceTol * v) << "k = " << k;
  }
}

TEST(FilteredDifference, SinusoidLagMatchesTheTransferFunction) {
  // y = sin(ωt): in steady state v[k] = |H| sin(ωkh + ∠H) with
  // H(e^{jωh}) = (1 − a)(1 − e^{−jωh})/h / (1 − a e^{−jωh}).
  const double w = 2 * std::numbers::pi * 50.0;  // 50 Hz
  FilteredDifference fd;
  fd.configure(500.0, kH);
  const double a = fd.pole();
  const std::complex<double> zi = std::exp(std::complex<double>(0, -w * kH));
  const std::complex<double> hv = (1.0 - a) * (1.0 - zi) / kH / (1.0 - a * zi);
  // The lag against the true velocity ω cos(ωt) is within one sample of the continuous
  // filter's atan(ω/ω_c)/ω: the difference's half-sample lag is offset by the filter's
  // delay-free discretization.
  const double lag_s = -std::arg(hv / std::complex<double>(0, w)) / w;
  EXPECT_NEAR(lag_s, std::atan(w / (2 * std::numbers::pi * 500.0)) / w, kH);
  // transient a^k < 1e-14 after 1000 steps (a ≈ 0.73); amplitude ω ≈ 314: tolerance ~1e-12·ω
  constexpr double kSteadyTol = 1e-9;
  for (int k = 0; k < 3000; ++k) {
    const AxisEstimate e = fd.step(std::sin(w * k * kH));
    if (k < 1000) continue;
    const double expected = std::abs(hv) * std::sin(w * k * kH + std::arg(hv));
    ASSERT_NEAR(e.velocity, expected, kSteadyTol * w) << "k = " << k;
  }
}

TEST(FilteredDifference, RejectsCutoffAboveNyquist) {
  FilteredDifference fd;
  EXPECT_THROW(fd.configure(6000.0, kH), InvalidInput);
  EXPECT_THROW(fd.configure(0.0, kH), InvalidInput);
  EXPECT_THROW(fd.configure(100.0, 0.0), InvalidInput);
}

TEST(SteadyStateKalman, DoubleIntegratorGainIsKalatasAlphaBeta) {
  // For q̈ = w (a0 = a1 = 0) with piecewise-constant white acceleration, the steady-state Kalman
  // filter is the α-β filter with tracking index λ = σ_a h²/σ_y (Kalata 1984; Bar-Shalom, Li,
  // Kirubarajan, "Estimation with Applications to Tracking and Navigation", 2001, §6.5.3):
  //   α = −(λ² + 8λ − (λ + 4)√(λ² + 8λ))/8,   β = (λ² + 4λ − λ√(λ² + 8λ))/4,
  // L = [α, β/h]. λ = 1: √9 = 3, α = −(1 + 8 − 15)/8 = 0.75, β = (1 + 4 − 3)/4 = 0.5.
  KalmanConfig c;
  c.model = {0.0, 0.0, 1.0};
  c.measurement_sigma = 1e-7;
  c.accel_noise_sigma = 1e-7 / (kH * kH);  // λ = 1
  SteadyStateKalman kf;
  kf.configure(c, kH);
  // The recursion stops at ‖ΔP‖ ≤ 1e-13‖P‖; the gain then carries ~1e-12 relative error.
  constexpr double kRiccatiTol = 1e-10;
  EXPECT_NEAR(kf.gain_position(), 0.75, kRiccatiTol);
  EXPECT_NEAR(kf.gain_velocity() * kH, 0.5, kRiccatiTol);
  // and at λ = 0.01 (a slower filter, the regime of a 0.1 µm sensor):
  const double lam = 0.01;
  const double root = std::sqrt(lam * lam + 8 * lam);
  const double alpha = -(lam * lam + 8 * lam - (lam + 4) * root) / 8;
  const double beta = (lam * lam + 4 * lam - lam * root) / 4;
  c.accel_noise_sigma = lam * 1e-7 / (kH * kH);
  kf.configure(c, kH);
  EXPECT_NEAR(kf.gain_position(), alpha, kRiccatiTol);
  EXPECT_NEAR(kf.gain_velocity() * kH, beta, kRiccatiTol);
  EXPECT_LT(kf.error_spectral_radius(), 1.0);
}

/// The true plant: exact ZOH of the axis model by Eigen's matrix exponential, with the input gain
/// g inside the exponential (the estimator multiplies g afterwards: a separate evaluation).
struct AxisPlant {
  Eigen::Matrix2d phi;
  Eigen::Vector2d gam;
  AxisPlant(const AxisModel& m, double h) {
    Eigen::Matrix3d aug = Eigen::Matrix3d::Zero();
    aug(0, 1) = 1.0;
    aug(1, 0) = -m.a0;
    aug(1, 1) = -m.a1;
    aug(1, 2) = m.g;
    const Eigen::Matrix3d e = (aug * h).exp();
    phi = e.topLeftCorner<2, 2>();
    gam = e.topRightCorner<2, 1>();
  }
};

TEST(SteadyStateKalman, ConvergesOnThePlanarAxisWithItsInput) {
  // PAPER eq. 1, axis x: C_M = −6.4, K_M = −523.0, K_F = 2.2 (open-loop unstable, +26.3 rad/s),
  // with g = K_F·K_a = 2.2·0.08 (K_a·K_s = 800 at K_s = 1e4 V/m, SYSTEM.md) m/s² per V.
  const AxisModel model{-523.0, -6.4, 2.2 * 0.08};
  KalmanConfig c;
  c.model = model;
  c.measurement_sigma = 1e-7;
  c.accel_noise_sigma = 0.1;
  SteadyStateKalman kf;
  kf.configure(c, kH);
  ASSERT_LT(kf.error_spectral_radius(), 0.95);
  // A noise-free trajectory driven by a known input (a 20 Hz sine command, which keeps the
  // unstable axis within µm over the horizon), started with a velocity the estimator does not
  // know: the error decays as ρ^k of (I − L C)Φ.
  const AxisPlant plant(model, kH);
  Eigen::Vector2d x(1e-5, 3e-3);
  kf.reset(0.0, 0.0);
  double u_prev = 0.0;
  double err0 = 0.0;
  for (int k = 0; k < 1200; ++k) {
    const AxisEstimate e = kf.step(x(0), u_prev);
    const double err = std::hypot((e.position - x(0)) / 1e-6, (e.velocity - x(1)) / 1e-3);
    if (k == 0) err0 = err;
    if (k > 800) {
      // ρ^800 < 1e-20 (ρ ≈ 0.93 at λ ≈ 0.01, checked below); what remains is rounding: the
      // unstable axis grows to ~1e-4 m over 0.12 s, ε·1e-4 m is 2e-14 µm, and the velocity gain
      // (~1e2/s) keeps that below 1e-11 mm/s. 1e-9 (in µm and mm/s) is far above both.
      ASSERT_LT(err, 1e-9 * (1 + err0)) << "k = " << k;
    }
    const double u = 0.5 * std::sin(2 * std::numbers::pi * 20.0 * k * kH);
    x = plant.phi * x + plant.gam * u;
    u_prev = u;
  }
}

TEST(SteadyStateKalman, ObserverRejectsUnstableErrorDynamics) {
  SteadyStateKalman kf;
  EXPECT_THROW(kf.configure_observer({0.0, 0.0, 1.0}, 0.0, 0.0, kH), InvalidInput);  // ρ = 1
  EXPECT_NO_THROW(kf.configure_observer({0.0, 0.0, 1.0}, 0.75, 0.5 / kH, kH));
  EXPECT_NEAR(kf.error_spectral_radius(), 0.5, 1e-12);  // α = 0.75, β = 0.5: poles 0.5, 0.5
}

TEST(SteadyStateKalman, BadNoiseLevelsAreRejected) {
  KalmanConfig c;
  c.model = {0, 0, 1};
  c.measurement_sigma = 0.0;
  SteadyStateKalman kf;
  EXPECT_THROW(kf.configure(c, kH), InvalidInput);
  c.measurement_sigma = 1e-7;
  c.accel_noise_sigma = std::nan("");
  EXPECT_THROW(kf.configure(c, kH), InvalidInput);
}

TEST(AlphaBeta, CriticallyDampedGains) {
  // p = exp(−ωh); ω h = 0.1 → p = 0.904837418…, α = 1 − p² = 0.181269246922…,
  // β = (1 − p)² = 0.009055917… (from exp(−0.1) = 0.9048374180359595)
  const AlphaBeta g = critically_damped_alpha_beta(1000.0, kH);
  const double p = 0.9048374180359595;
  EXPECT_NEAR(g.alpha, 1 - p * p, 4 * kEps);
  EXPECT_NEAR(g.beta, (1 - p) * (1 - p), 4 * kEps);
  // the error dynamics then have the double pole p: the observer form agrees
  SteadyStateKalman obs;
  obs.configure_observer({0.0, 0.0, 1.0}, g.alpha, g.beta / kH, kH);
  EXPECT_NEAR(obs.error_spectral_radius(), p, 1e-7);  // a double root is sensitive: √ε
}

TEST(AlphaBeta, TracksARampWithoutErrorAndLagsASineByItsTransferFunction) {
  AlphaBetaTracker ab;
  const AlphaBeta g = critically_damped_alpha_beta(2 * std::numbers::pi * 200.0, kH);
  ab.configure(g, kH);
  // ramp: a type-2 tracker has no steady-state error on constant velocity
  const double v = 1e-3;
  for (int k = 0; k < 2000; ++k) {
    const AxisEstimate e = ab.step(1e-4 + v * k * kH);
    if (k > 1500) {
      ASSERT_NEAR(e.velocity, v, 1e-9 * v) << "k = " << k;
    }
  }
  // sine: x[k] = M x[k−1] + K y[k], M = (I − K H)F, F = [1 h; 0 1], H = [1 0], K = [α; β/h];
  // velocity transfer Hv(z) = [0 1](I − M z⁻¹)⁻¹ K.
  Eigen::Matrix2d f;
  f << 1, kH, 0, 1;
  Eigen::Vector2d kk(g.alpha, g.beta / kH);
  Eigen::Matrix2d ikh = Eigen::Matrix2d::Identity();
  ikh.col(0) -= kk;
  const Eigen::Matrix2cd m = (ikh * f).cast<std::complex<double>>();
  const double w = 2 * std::numbers::pi * 30.0;
  const std::complex<double> zi = std::exp(std::complex<double>(0, -w * kH));
  const Eigen::Vector2cd resp =
      (Eigen::Matrix2cd::Identity() - m * zi).inverse() * kk.cast<std::complex<double>>();
  const std::complex<double> hv = resp(1);
  ab.reset_to_next_measurement(0.0);
  constexpr double kSteadyTol = 1e-8;  // transient p^k with p = 0.88: < 1e-50 after 1000 steps
  for (int k = 0; k < 3000; ++k) {
    const AxisEstimate e = ab.step(std::sin(w * k * kH));
    if (k < 1000) continue;
    ASSERT_NEAR(e.velocity, std::abs(hv) * std::sin(w * k * kH + std::arg(hv)), kSteadyTol * w)
        << "k = " << k;
  }
}

TEST(AlphaBeta, StabilityConditionsAreEnforced) {
  AlphaBetaTracker ab;
  EXPECT_THROW(ab.configure({0.0, 0.1}, kH), InvalidInput);
  EXPECT_THROW(ab.configure({1.5, 1.1}, kH), InvalidInput);  // 2α + β = 4.1 > 4
  EXPECT_NO_THROW(ab.configure({1.5, 0.9}, kH));
}

TEST(VelocityEstimator, DispatchesToTheConfiguredKind) {
  // Each kind, on the same ramp, ends at the ramp's velocity.
  const double v = 5e-4;
  for (VelocityEstimatorKind kind :
       {VelocityEstimatorKind::kFilteredDifference, VelocityEstimatorKind::kKalman,
        VelocityEstimatorKind::kAlphaBeta}) {
    VelocityEstimatorConfig c;
    c.kind = kind;
    c.kalman.model = {0.0, 0.0, 1.0};
    c.kalman.accel_noise_sigma = 10.0;
    VelocityEstimator est;
    est.configure(c, kH);
    EXPECT_EQ(est.kind(), kind);
    AxisEstimate e;
    for (int k = 0; k < 20000; ++k) e = est.step(v * k * kH, 0.0);
    EXPECT_NEAR(e.velocity, v, 1e-6 * v) << to_string(kind);
    EXPECT_NEAR(e.position, v * 19999 * kH, 1e-9) << to_string(kind);
  }
}

}  // namespace
}  // namespace maglev::rt
