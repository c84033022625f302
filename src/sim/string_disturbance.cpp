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
  for (int s = 0; s < kMaxStrings; ++s) {
    const auto& g = geo_[static_cast<std::size_t>(s < n_ ? s : 0)];
    ring_x_[s] = g.ring[0];
    ring_y_[s] = g.ring[1];
    ring_z_[s] = g.ring[2];
    anchor_x_[s] = g.anchor[0];
    anchor_y_[s] = g.anchor[1];
    anchor_z_[s] = g.anchor[2];
  }
  sync_lanes();
}

void StringDisturbance::sync_lanes() noexcept {
  for (int s = 0; s < kMaxStrings; ++s) {
    const auto i = static_cast<std::size_t>(s < n_ ? s : 0);
    k_lanes_[s] = k_[i];
    rest_lanes_[s] = rest_[i];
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
  sync_lanes();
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
  sync_lanes();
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
  using L4 = Eigen::Array<double, kLanes, 1>;
  // Per string, lane-wise, the operations of tension_and_direction in the same order.
  alignas(16) double tension[kMaxStrings], dir_x[kMaxStrings], dir_y[kMaxStrings],
      dir_z[kMaxStrings], arm_x[kMaxStrings], arm_y[kMaxStrings], arm_z[kMaxStrings];
  const double ax = q[3], ay = q[4], az = q[5];
  const double wx = qd[3], wy = qd[4], wz = qd[5];
  for (int c0 = 0; c0 < n_; c0 += kLanes) {
    const L4 rx = ring_x_.segment<kLanes>(c0), ry = ring_y_.segment<kLanes>(c0),
             rz = ring_z_.segment<kLanes>(c0);
    const L4 a0 = rx + ay * rz - az * ry;
    const L4 a1 = ry + az * rx - ax * rz;
    const L4 a2 = rz + ax * ry - ay * rx;
    const L4 v0 = qd[0] + wy * a2 - wz * a1;
    const L4 v1 = qd[1] + wz * a0 - wx * a2;
    const L4 v2 = qd[2] + wx * a1 - wy * a0;
    const L4 d0 = anchor_x_.segment<kLanes>(c0) - (q[0] + a0);
    const L4 d1 = anchor_y_.segment<kLanes>(c0) - (q[1] + a1);
    const L4 d2 = anchor_z_.segment<kLanes>(c0) - (q[2] + a2);
    const L4 len = (d0 * d0 + d1 * d1 + d2 * d2).sqrt();
    const L4 e0 = d0 / len, e1 = d1 / len, e2 = d2 / len;
    const L4 stretch = len - rest_lanes_.segment<kLanes>(c0);
    const L4 ldot = -(e0 * v0 + e1 * v1 + e2 * v2);
    const L4 pull = k_lanes_.segment<kLanes>(c0) * stretch + c_ * ldot;
    // max(0, pull) when stretched, 0 when slack (a string cannot push).
    const L4 t = (stretch > 0.0).select((pull > 0.0).select(pull, L4::Zero()), L4::Zero());
    Eigen::Map<L4>(tension + c0) = t;
    Eigen::Map<L4>(dir_x + c0) = e0;
    Eigen::Map<L4>(dir_y + c0) = e1;
    Eigen::Map<L4>(dir_z + c0) = e2;
    Eigen::Map<L4>(arm_x + c0) = a0;
    Eigen::Map<L4>(arm_y + c0) = a1;
    Eigen::Map<L4>(arm_z + c0) = a2;
  }
  rt::AxisVector f{};
  for (int s = 0; s < n_; ++s) {  // summed in string order, as before
    const double T = tension[s];
    if (T == 0.0) continue;
    const double F[3] = {T * dir_x[s], T * dir_y[s], T * dir_z[s]};
    f[0] += F[0];
    f[1] += F[1];
    f[2] += F[2];
    f[3] += arm_y[s] * F[2] - arm_z[s] * F[1];
    f[4] += arm_z[s] * F[0] - arm_x[s] * F[2];
    f[5] += arm_x[s] * F[1] - arm_y[s] * F[0];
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
