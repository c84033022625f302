#pragma once
/// @file The forced disturbance of PAPER Fig. 6: a rigid ring on top of the manipulator tied by
/// elastic strings to a fixed frame, so that the manipulator's own motion makes irregular forces.
///
/// String s runs from its anchor a_s (fixed) to its attachment point p_s(q) = c + R(α) r_s on the
/// ring (c = [x y z], α = [ψ φ θ], R ≈ I + [α]× for the mrad-scale angles of the machine). With
/// d = a_s − p_s, L = |d| and L̇ = −(d/L)·ṗ_s its tension is
///   T = max(0, k_s(t) (L − L0_s(t)) + c L̇)   when L > L0_s(t),   T = 0 otherwise (slack),
/// so a string pulls towards its anchor and never pushes. The force T d/L and the torque
/// r_s × (T d/L) are turned into accelerations of eq. 1 by the mass and the inertia.
/// Irregularity: k_s(t) = k(1 + σ_k ξ_s(t)) (floored at 0) and L0_s(t) = L0 + σ_L η_s(t), ξ, η
/// unit-variance Ornstein–Uhlenbeck processes with correlation times τ_k, τ_L, sampled exactly
/// once per control sample (ξ ← ρ ξ + √(1−ρ²) N(0,1), ρ = e^{−Ts/τ}).
#include <Eigen/Core>
#include <array>

#include "realtime/controller.h"
#include "sim/config.h"
#include "sim/random.h"

namespace maglev::sim {

class StringDisturbance {
 public:
  static constexpr int kMaxStrings = 16;

  /// InvalidInput on an inconsistent configuration (checked by the [disturbance] key table too,
  /// sim/config.h).
  StringDisturbance(const DisturbanceConfig& config, double Ts);

  /// Restarts the irregularity from a fresh stream: ξ, η drawn from their stationary law.
  void reset(RandomStream& rng) noexcept;
  /// Advances the irregularity by one control sample.
  void advance(RandomStream& rng) noexcept;

  /// Adds the strings' accelerations at pose q and rate q̇ (eq. 1 coordinates) to `acc`.
  void add_acceleration(const double* q, const double* qd, rt::AxisVector& acc) const noexcept;

  /// Tension of string s at pose q, rate q̇ (N; 0 when slack). For tests and traces.
  double tension(int s, const double* q, const double* qd) const noexcept;
  /// Generalised force (N and N·m) at q, q̇.
  rt::AxisVector generalised_force(const double* q, const double* qd) const noexcept;

  int strings() const noexcept { return n_; }
  double rest_length(int s) const noexcept { return rest_[static_cast<std::size_t>(s)]; }

 private:
  struct Geometry {
    std::array<double, 3> anchor{};  // a_s, world frame, m
    std::array<double, 3> ring{};    // r_s, body frame, m
  };
  double tension_and_direction(int s, const double* q, const double* qd, double dir[3],
                               double arm[3]) const noexcept;

  std::array<Geometry, kMaxStrings> geo_{};
  // The same geometry by coordinate, for generalised_force(): the strings are evaluated four at
  // a time with Eigen's packet arithmetic (IEEE lane by lane: bitwise the scalar formulas of
  // tension_and_direction; tested). Unused lanes repeat string 0 and are never summed.
  static constexpr int kLanes = 4;
  using Lanes = Eigen::Array<double, kMaxStrings, 1>;
  Lanes ring_x_ = Lanes::Zero(), ring_y_ = Lanes::Zero(), ring_z_ = Lanes::Zero();
  Lanes anchor_x_ = Lanes::Zero(), anchor_y_ = Lanes::Zero(), anchor_z_ = Lanes::Zero();
  Lanes k_lanes_ = Lanes::Zero(), rest_lanes_ = Lanes::Zero();
  void sync_lanes() noexcept;
  std::array<double, kMaxStrings> xi_{}, eta_{};
  std::array<double, kMaxStrings> k_{}, rest_{};
  int n_ = 0;
  double k0_ = 0, c_ = 0, l0_ = 0, sig_k_ = 0, sig_l_ = 0, rho_k_ = 0, rho_l_ = 0;
  double inv_mass_ = 0, inv_inertia_ = 0;
};

}  // namespace maglev::sim
