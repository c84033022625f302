#include "sim/string_disturbance.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/checks.h"

namespace maglev::sim {

StringDisturbance::StringDisturbance(const DisturbanceConfig& c, double Ts) {
  demand(c.strings >= 1 && c.strings <= kMaxStrings, "StringDisturbance", "1..16 strings");
  demand(Ts > 0, "StringDisturbance", "sample time must be positive");
  n_ = c.strings;
  for (int s = 0; s < n_; ++s) {
    const double az = 2.0 * std::numbers::pi * s / n_;
    auto& g = geo_[static_cast<std::size_t>(s)];
    g.ring = {c.ring_radius_m * std::cos(az), c.ring_radius_m * std::sin(az), 0.0};
    g.anchor = {c.anchor_radius_m * std::cos(az), c.anchor_radius_m * std::sin(az),
                c.anchor_height_m};
  }
  const double dr = c.anchor_radius_m - c.ring_radius_m;
  const double length0 = std::sqrt(dr * dr + c.anchor_height_m * c.anchor_height_m);
  demand(length0 > c.pretension_m, "StringDisturbance", "pretension longer than the string");
  l0_ = length0 - c.pretension_m;
  k0_ = c.stiffness_n_per_m;
  c_ = c.damping_ns_per_m;
  sig_k_ = c.stiffness_variation;
  sig_l_ = c.rest_length_variation_m;
  rho_k_ = std::exp(-Ts / c.stiffness_correlation_s);
  rho_l_ = std::exp(-Ts / c.rest_length_correlation_s);
  inv_mass_ = 1.0 / c.mass_kg;
  inv_inertia_ = 1.0 / c.inertia_kgm2;
  for (int s = 0; s < n_; ++s) {
    k_[static_cast<std::size_t>(s)] = k0_;
    rest_[static_cast<std::size_t>(s)] = l0_;
  }
}

void StringDisturbance::reset(RandomStream& rng) noexcept {
  for (int s = 0; s < n_; ++s) {
    const auto i = static_cast<std::size_t>(s);
    xi_[i] = rng.normal();
    eta_[i] = rng.normal();
    k_[i] = std::max(0.0, k0_ * (1.0 + sig_k_ * xi_[i]));
    rest_[i] = l0_ + sig_l_ * eta_[i];
  }
}

void StringDisturbance::advance(RandomStream& rng) noexcept {
  const double gk = std::sqrt(1.0 - rho_k_ * rho_k_), gl = std::sqrt(1.0 - rho_l_ * rho_l_);
  for (int s = 0; s < n_; ++s) {
    const auto i = static_cast<std::size_t>(s);
    xi_[i] = rho_k_ * xi_[i] + gk * rng.normal();
    eta_[i] = rho_l_ * eta_[i] + gl * rng.normal();
    k_[i] = std::max(0.0, k0_ * (1.0 + sig_k_ * xi_[i]));
    rest_[i] = l0_ + sig_l_ * eta_[i];
  }
}

double StringDisturbance::tension_and_direction(int s, const double* q, const double* qd,
                                                double dir[3], double arm[3]) const noexcept {
  const auto i = static_cast<std::size_t>(s);
  const auto& g = geo_[i];
  const double* r = g.ring.data();
  // Small-angle rotation, α = [ψ φ θ] about x, y, z: R r ≈ r + α × r.
  const double ax = q[3], ay = q[4], az = q[5];
  arm[0] = r[0] + ay * r[2] - az * r[1];
  arm[1] = r[1] + az * r[0] - ax * r[2];
  arm[2] = r[2] + ax * r[1] - ay * r[0];
  const double p[3] = {q[0] + arm[0], q[1] + arm[1], q[2] + arm[2]};
  // ṗ = ċ + ω × (R r), ω ≈ α̇.
  const double wx = qd[3], wy = qd[4], wz = qd[5];
  const double v[3] = {qd[0] + wy * arm[2] - wz * arm[1], qd[1] + wz * arm[0] - wx * arm[2],
                       qd[2] + wx * arm[1] - wy * arm[0]};
  double d[3] = {g.anchor[0] - p[0], g.anchor[1] - p[1], g.anchor[2] - p[2]};
  const double L = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  for (int k = 0; k < 3; ++k) dir[k] = d[k] / L;
  const double stretch = L - rest_[i];
  if (stretch <= 0.0) return 0.0;  // slack: a string cannot push
  const double Ldot = -(dir[0] * v[0] + dir[1] * v[1] + dir[2] * v[2]);
  return std::max(0.0, k_[i] * stretch + c_ * Ldot);
}

double StringDisturbance::tension(int s, const double* q, const double* qd) const noexcept {
  double dir[3], arm[3];
  return tension_and_direction(s, q, qd, dir, arm);
}

rt::AxisVector StringDisturbance::generalised_force(const double* q,
                                                    const double* qd) const noexcept {
  rt::AxisVector f{};
  for (int s = 0; s < n_; ++s) {
    double dir[3], arm[3];
    const double T = tension_and_direction(s, q, qd, dir, arm);
    if (T == 0.0) continue;
    const double F[3] = {T * dir[0], T * dir[1], T * dir[2]};
    f[0] += F[0];
    f[1] += F[1];
    f[2] += F[2];
    f[3] += arm[1] * F[2] - arm[2] * F[1];
    f[4] += arm[2] * F[0] - arm[0] * F[2];
    f[5] += arm[0] * F[1] - arm[1] * F[0];
  }
  return f;
}

void StringDisturbance::add_acceleration(const double* q, const double* qd,
                                         rt::AxisVector& acc) const noexcept {
  const rt::AxisVector f = generalised_force(q, qd);
  for (int i = 0; i < 3; ++i)
    acc[static_cast<std::size_t>(i)] += f[static_cast<std::size_t>(i)] * inv_mass_;
  for (int i = 3; i < 6; ++i)
    acc[static_cast<std::size_t>(i)] += f[static_cast<std::size_t>(i)] * inv_inertia_;
}

}  // namespace maglev::sim
