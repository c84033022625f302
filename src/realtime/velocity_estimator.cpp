#include "realtime/velocity_estimator.h"

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <numbers>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>

#include "core/checks.h"
#include "core/number_text.h"

namespace maglev::rt {

namespace {

void demand_ts(double Ts, const char* where) {
  demand(std::isfinite(Ts) && Ts > 0.0, where, "Ts must be a finite sample time > 0 s");
}

/// Spectral radius of a real 2×2 matrix from its trace and determinant.
double spectral_radius_2x2(const Eigen::Matrix2d& m) {
  const double tr = m.trace();
  const double det = m.determinant();
  const std::complex<double> disc = std::sqrt(std::complex<double>(tr * tr / 4.0 - det));
  return std::max(std::abs(tr / 2.0 + disc), std::abs(tr / 2.0 - disc));
}

/// Exact ZOH of ẋ = [0 1; −a0 −a1] x + [0; 1] w over h: exp([A b; 0 0]·h) = [Φ G; 0 1]
/// (Van Loan 1978, IEEE TAC 23(3)).
void discretize_axis(const AxisModel& m, double h, Eigen::Matrix2d& phi, Eigen::Vector2d& g_unit) {
  Eigen::Matrix3d aug = Eigen::Matrix3d::Zero();
  aug(0, 1) = 1.0;
  aug(1, 0) = -m.a0;
  aug(1, 1) = -m.a1;
  aug(1, 2) = 1.0;
  const Eigen::Matrix3d e = (aug * h).exp();
  phi = e.topLeftCorner<2, 2>();
  g_unit = e.topRightCorner<2, 1>();
}

void demand_model(const AxisModel& m, const char* where) {
  demand(std::isfinite(m.a0), where, "model.a0 is not a finite number");
  demand(std::isfinite(m.a1), where, "model.a1 is not a finite number");
  demand(std::isfinite(m.g), where, "model.g is not a finite number");
}

}  // namespace

// ---------------------------------------------------------------- (a) filtered difference

void FilteredDifference::configure(double cutoff_hz, double Ts) {
  constexpr const char* kWhere = "FilteredDifference::configure";
  demand_ts(Ts, kWhere);
  demand(std::isfinite(cutoff_hz) && cutoff_hz > 0.0, kWhere, "cutoff_hz must be > 0");
  demand(cutoff_hz < 0.5 / Ts, kWhere, "cutoff_hz must be below the Nyquist frequency 1/(2 Ts)");
  h_ = Ts;
  // Pole of the ZOH-matched first-order low-pass 1/(1 + s/ω_c): exact at every frequency's decay.
  a_ = std::exp(-2.0 * std::numbers::pi * cutoff_hz * Ts);
  reset_to_next_measurement(0.0);
}

void FilteredDifference::reset(double y0, double v0) noexcept {
  y_prev_ = y0;
  v_ = v0;
  have_prev_ = true;
}

void FilteredDifference::reset_to_next_measurement(double v0) noexcept {
  v_ = v0;
  have_prev_ = false;
}

// ---------------------------------------------------------------- (b) steady-state Kalman

void SteadyStateKalman::configure(const KalmanConfig& config, double Ts) {
  constexpr const char* kWhere = "SteadyStateKalman::configure";
  demand_ts(Ts, kWhere);
  demand_model(config.model, kWhere);
  demand(std::isfinite(config.accel_noise_sigma) && config.accel_noise_sigma > 0.0, kWhere,
         "accel_noise_sigma must be a finite value > 0");
  demand(std::isfinite(config.measurement_sigma) && config.measurement_sigma > 0.0, kWhere,
         "measurement_sigma must be a finite value > 0");
  demand(config.max_riccati_iterations > 0, kWhere, "max_riccati_iterations must be > 0");
  demand(std::isfinite(config.riccati_rel_tol) && config.riccati_rel_tol > 0.0, kWhere,
         "riccati_rel_tol must be > 0");

  Eigen::Matrix2d phi;
  Eigen::Vector2d g_unit;
  discretize_axis(config.model, Ts, phi, g_unit);
  // Piecewise-constant white acceleration w[k] (variance σ_a²) enters like the input: Q = σ_a² G
  // Gᵀ. Scale the states so that the recursion is well conditioned for positions of µm and
  // velocities of mm/s: work in units where σ_y = 1 (P scales by 1/σ_y², L is scale-free).
  const double sy = config.measurement_sigma;
  const double ratio = config.accel_noise_sigma / sy;
  const Eigen::Matrix2d q = ratio * ratio * g_unit * g_unit.transpose();
  const double r = 1.0;
  Eigen::Matrix2d p = q;  // predicted covariance P⁻, started at Q (the monotone sequence from 0)
  Eigen::Vector2d k = Eigen::Vector2d::Zero();
  int it = 0;
  bool converged = false;
  for (; it < config.max_riccati_iterations; ++it) {
    // Measurement update (C = [1 0]): K = P⁻Cᵀ/(C P⁻ Cᵀ + R), P = (I − K C) P⁻ (Joseph form for
    // symmetry and positivity in floating point).
    const double s = p(0, 0) + r;
    k = p.col(0) / s;
    Eigen::Matrix2d ikc = Eigen::Matrix2d::Identity();
    ikc.col(0) -= k;
    const Eigen::Matrix2d pf = ikc * p * ikc.transpose() + r * k * k.transpose();
    const Eigen::Matrix2d pn = phi * pf * phi.transpose() + q;
    const double change = (pn - p).norm();
    p = 0.5 * (pn + pn.transpose());
    if (!std::isfinite(change)) break;
    if (change <= config.riccati_rel_tol * p.norm()) {
      converged = true;
      ++it;
      break;
    }
  }
  demand(converged, kWhere,
         "the Riccati recursion did not converge in max_riccati_iterations (" +
             std::to_string(config.max_riccati_iterations) +
             "); the noise ratio accel_noise_sigma/measurement_sigma may be extreme");
  k = p.col(0) / (p(0, 0) + r);
  iterations_ = it;
  configure_observer(config.model, k(0), k(1), Ts);
  iterations_ = it;
}

void SteadyStateKalman::configure_observer(const AxisModel& model, double l_q, double l_v,
                                           double Ts) {
  constexpr const char* kWhere = "SteadyStateKalman::configure_observer";
  demand_ts(Ts, kWhere);
  demand_model(model, kWhere);
  demand(std::isfinite(l_q) && std::isfinite(l_v), kWhere, "the gain L is not finite");
  Eigen::Matrix2d phi;
  Eigen::Vector2d g_unit;
  discretize_axis(model, Ts, phi, g_unit);
  // Error of the filtered estimate: e[k|k] = (I − L C) Φ e[k−1|k−1].
  Eigen::Matrix2d ilc = Eigen::Matrix2d::Identity();
  ilc(0, 0) -= l_q;
  ilc(1, 0) -= l_v;
  const double rho = spectral_radius_2x2(ilc * phi);
  demand(rho < 1.0, kWhere,
         "the estimation-error dynamics (I - L C) Phi are not stable (spectral radius " +
             fixed_text(rho, 6) + ")");
  h_ = Ts;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) phi_[i][j] = phi(i, j);
  gam_[0] = model.g * g_unit(0);
  gam_[1] = model.g * g_unit(1);
  lq_ = l_q;
  lv_ = l_v;
  rho_ = rho;
  iterations_ = 0;
  reset_to_next_measurement(0.0);
}

void SteadyStateKalman::reset(double q0, double v0) noexcept {
  q_ = q0;
  v_ = v0;
  pending_init_ = false;
}

void SteadyStateKalman::reset_to_next_measurement(double v0) noexcept {
  v_ = v0;
  pending_init_ = true;
}

// ---------------------------------------------------------------- (c) alpha-beta

AlphaBeta critically_damped_alpha_beta(double omega, double Ts) {
  constexpr const char* kWhere = "critically_damped_alpha_beta";
  demand_ts(Ts, kWhere);
  demand(std::isfinite(omega) && omega > 0.0, kWhere, "omega must be a finite value > 0");
  const double p = std::exp(-omega * Ts);
  return {1.0 - p * p, (1.0 - p) * (1.0 - p)};
}

void AlphaBetaTracker::configure(const AlphaBeta& gains, double Ts) {
  constexpr const char* kWhere = "AlphaBetaTracker::configure";
  demand_ts(Ts, kWhere);
  demand(std::isfinite(gains.alpha) && gains.alpha > 0.0, kWhere, "alpha must be > 0");
  demand(std::isfinite(gains.beta) && gains.beta > 0.0, kWhere, "beta must be > 0");
  // Jury conditions for z² − (2 − α − β) z + (1 − α): α > 0, β > 0, 4 − 2α − β > 0.
  demand(4.0 - 2.0 * gains.alpha - gains.beta > 0.0, kWhere,
         "alpha and beta must satisfy 2*alpha + beta < 4 (stability)");
  h_ = Ts;
  gains_ = gains;
  reset_to_next_measurement(0.0);
}

void AlphaBetaTracker::reset(double q0, double v0) noexcept {
  q_ = q0;
  v_ = v0;
  pending_init_ = false;
}

void AlphaBetaTracker::reset_to_next_measurement(double v0) noexcept {
  v_ = v0;
  pending_init_ = true;
}

// ---------------------------------------------------------------- selection

const char* to_string(VelocityEstimatorKind kind) noexcept {
  switch (kind) {
    case VelocityEstimatorKind::kFilteredDifference:
      return "filtered_difference";
    case VelocityEstimatorKind::kKalman:
      return "kalman";
    case VelocityEstimatorKind::kAlphaBeta:
      return "alpha_beta";
  }
  return "unknown";
}

void VelocityEstimator::configure(const VelocityEstimatorConfig& config, double Ts) {
  switch (config.kind) {
    case VelocityEstimatorKind::kFilteredDifference:
      fd_.configure(config.cutoff_hz, Ts);
      break;
    case VelocityEstimatorKind::kKalman:
      kalman_.configure(config.kalman, Ts);
      break;
    case VelocityEstimatorKind::kAlphaBeta:
      ab_.configure(config.alpha_beta.alpha == 0.0
                        ? critically_damped_alpha_beta(config.alpha_beta_bandwidth, Ts)
                        : config.alpha_beta,
                    Ts);
      break;
    default:
      throw InvalidInput("VelocityEstimator::configure: unknown kind");
  }
  kind_ = config.kind;
}

void VelocityEstimator::reset(double q0, double v0) noexcept {
  switch (kind_) {
    case VelocityEstimatorKind::kFilteredDifference:
      fd_.reset(q0, v0);
      break;
    case VelocityEstimatorKind::kKalman:
      kalman_.reset(q0, v0);
      break;
    case VelocityEstimatorKind::kAlphaBeta:
      ab_.reset(q0, v0);
      break;
  }
}

void VelocityEstimator::reset_to_next_measurement(double v0) noexcept {
  switch (kind_) {
    case VelocityEstimatorKind::kFilteredDifference:
      fd_.reset_to_next_measurement(v0);
      break;
    case VelocityEstimatorKind::kKalman:
      kalman_.reset_to_next_measurement(v0);
      break;
    case VelocityEstimatorKind::kAlphaBeta:
      ab_.reset_to_next_measurement(v0);
      break;
  }
}

}  // namespace maglev::rt
