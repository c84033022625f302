#include "sim/true_plant.h"

#include <cmath>
#include <numbers>
#include <unsupported/Eigen/MatrixFunctions>

#include "core/checks.h"

namespace maglev::sim {

Matrix zoh_discretize(const Matrix& A, const Matrix& B, double h) {
  const Eigen::Index n = A.rows(), m = B.cols();
  Matrix M = Matrix::Zero(n + m, n + m);
  M.topLeftCorner(n, n) = A * h;
  M.topRightCorner(n, m) = B * h;
  const Matrix E = M.exp();  // Padé with scaling and squaring (Higham 2005), Eigen unsupported
  return E.topRows(n);
}

TruePlant::TruePlant(const DesignModel& model, const SimConfig& c, double Ts) {
  demand(std::isfinite(Ts) && Ts > 0, "TruePlant", "sample time must be positive");
  constexpr int n = rt::kAxes;
  A_ = Matrix::Zero(kStates, kStates);
  Bu_ = Matrix::Zero(kStates, n);
  Ba_ = Matrix::Zero(kStates, n);
  const double tau = 1.0 / (2.0 * std::numbers::pi * c.amplifier_bandwidth_hz);
  for (int i = 0; i < n; ++i) {
    const AxisModel& ax = model[static_cast<std::size_t>(i)];
    demand(std::isfinite(ax.a0) && std::isfinite(ax.a1) && std::isfinite(ax.b), "TruePlant",
           "model entries must be finite");
    demand(ax.b > 0 && ax.ka > 0 && ax.ks > 0, "TruePlant",
           "force gain, amplifier gain and sensor gain must be positive");
    force_gain_[static_cast<std::size_t>(i)] = (1.0 + c.force_gain_error) * ax.b;
    A_(i, n + i) = 1.0;
    A_(n + i, i) = -(1.0 + c.stiffness_error) * ax.a0;
    A_(n + i, n + i) = -(1.0 + c.damping_error) * ax.a1;
    for (int j = 0; j < n; ++j)
      A_(n + i, 2 * n + j) =
          force_gain_[static_cast<std::size_t>(i)] * (i == j ? 1.0 : c.cross_coupling);
    A_(2 * n + i, 2 * n + i) = -1.0 / tau;
    Bu_(2 * n + i, i) = ax.ka / tau;
    Ba_(n + i, i) = 1.0;
    // Rotations move the actuator gaps by lever_arm·angle.
    gap_scale_[static_cast<std::size_t>(i)] = (i < 3 ? 1.0 : c.lever_arm_m) / c.gap_nominal_m;
  }
  gap_exponent_ = c.gap_force_exponent;
  // ½[(1 − δ)^-n + (1 + δ)^-n] = Σ_k C(n + 2k − 1, 2k) δ^{2k}: the odd terms of the two binomial
  // series cancel. gap_series_[t] is the coefficient of δ^{2(t+1)}.
  double coef = 1.0;
  for (int k = 1; k <= 2 * kGapTerms; ++k) {
    coef *= (gap_exponent_ + k - 1) / k;
    if (k % 2 == 0) gap_series_[static_cast<std::size_t>(k / 2 - 1)] = coef;
  }
  limit_ = c.command_limit_v;
  substeps_ = c.substeps;
  h_ = Ts / c.substeps;
  // Factored exact map: one 3-state system per axis, [q q̇ i] with unit current-to-acceleration
  // gain, current input scaled so that a unit input drives i to 1, plus the acceleration input.
  alpha_ = std::exp(-h_ / tau);
  for (int i = 0; i < n; ++i) {
    Matrix A3 = Matrix::Zero(3, 3), B3 = Matrix::Zero(3, 2);
    A3(0, 1) = 1.0;
    A3(1, 0) = A_(n + i, i);
    A3(1, 1) = A_(n + i, n + i);
    A3(1, 2) = 1.0;
    A3(2, 2) = -1.0 / tau;
    B3(2, 0) = 1.0 / tau;
    B3(1, 1) = 1.0;
    const Matrix PG = zoh_discretize(A3, B3, h_);
    const auto k = static_cast<std::size_t>(i);
    map_.p00[k] = PG(0, 0);
    map_.p01[k] = PG(0, 1);
    map_.p10[k] = PG(1, 0);
    map_.p11[k] = PG(1, 1);
    map_.psi0[k] = PG(0, 2);
    map_.psi1[k] = PG(1, 2);
    map_.th0[k] = PG(0, 3);
    map_.th1[k] = PG(1, 3);
    map_.ga0[k] = PG(0, 4);
    map_.ga1[k] = PG(1, 4);
    ka_[static_cast<std::size_t>(i)] = model[static_cast<std::size_t>(i)].ka;
  }
  G_ = A_.block(n, 2 * n, n, n);
}

void TruePlant::hold_command(const rt::AxisVector& u) noexcept {
  for (int i = 0; i < rt::kAxes; ++i)
    held_current_[i] = ka_[static_cast<std::size_t>(i)] * u[static_cast<std::size_t>(i)];
  held_force_ = G_ * held_current_;
}

void TruePlant::advance(const rt::AxisVector& acc) noexcept {
  constexpr int n = rt::kAxes;
  const Eigen::Matrix<double, n, 1> f0 = G_ * x_.segment<n>(2 * n);
  const AxisMaps& m = map_;
  double* x = x_.data();
  const double* hf = held_force_.data();
  const double* hc = held_current_.data();
  for (std::size_t k = 0; k < static_cast<std::size_t>(n); ++k) {
    const double q = x[k], v = x[n + k];
    x[k] = m.p00[k] * q + m.p01[k] * v + m.psi0[k] * f0[k] + m.th0[k] * hf[k] + m.ga0[k] * acc[k];
    x[n + k] =
        m.p10[k] * q + m.p11[k] * v + m.psi1[k] * f0[k] + m.th1[k] * hf[k] + m.ga1[k] * acc[k];
    x[2 * n + k] = alpha_ * x[2 * n + k] + (1.0 - alpha_) * hc[k];
  }
}

void TruePlant::saturate(rt::AxisVector& u) const noexcept {
  for (double& v : u) v = std::clamp(v, -limit_, limit_);
}

void TruePlant::add_gap_acceleration(rt::AxisVector& acc) const noexcept {
  if (gap_exponent_ == 0.0) return;
  // Axis by axis the same operations; written as loops over the six axes with the Horner steps
  // outside, so that they vectorise across axes.
  const double* x = x_.data();
  double d2[rt::kAxes], s[rt::kAxes];
  for (std::size_t k = 0; k < rt::kAxes; ++k) {
    // |δ/g0| < 1 is guaranteed while the controller keeps q within range (1 mm < g0).
    const double d = x[k] * gap_scale_[k];
    d2[k] = d * d;
    s[k] = gap_series_[kGapTerms - 1];
  }
  // g(δ) − 1 = Σ_{k≥1} c_k δ^{2k} by Horner (the constant term 1 removed).
  for (int t = kGapTerms - 2; t >= 0; --t) {
    const double c = gap_series_[static_cast<std::size_t>(t)];
    for (std::size_t k = 0; k < rt::kAxes; ++k) s[k] = s[k] * d2[k] + c;
  }
  for (std::size_t k = 0; k < rt::kAxes; ++k)
    acc[k] += force_gain_[k] * (s[k] * d2[k]) * x[2 * rt::kAxes + k];
}

void TruePlant::substep(const rt::AxisVector& u, const rt::AxisVector& acc) noexcept {
  hold_command(u);
  advance(acc);
}

}  // namespace maglev::sim
