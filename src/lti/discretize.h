#pragma once
/// @file Discretization of a continuous system with sample time Ts (MATLAB/Octave `c2d`).
#include <string_view>

#include "lti/state_space.h"

namespace maglev::lti {

enum class DiscretizationMethod {
  kZoh,     ///< zero-order hold: the input is held over each sample interval
  kFoh,     ///< first-order (triangle) hold: the input is interpolated linearly between samples
  kTustin,  ///< bilinear map s = k (z − 1)/(z + 1), k = 2/Ts, or k = ω/tan(ωTs/2) with prewarp ω
};

/// The discrete system (Ts > 0) equivalent to the continuous `sys` under `method`.
/// - zoh: [Φ Γ; 0 I] = exp([A B; 0 0]·Ts); A_d = Φ, B_d = Γ, C, D unchanged
///   (Franklin, Powell & Workman 1998, "Digital Control of Dynamic Systems", §6.3).
/// - foh: [Φ Γ1 Γ2; 0 I I; 0 0 I] = exp([A B 0; 0 0 I/Ts; 0 0 0]·Ts); with the state
///   ξ[k] = x[k] − Γ2 u[k]: A_d = Φ, B_d = Γ1 + (Φ − I) Γ2, C_d = C, D_d = D + C Γ2
///   (ibid. §6.3.2; the same system as Octave's control package `c2d(…, 'foh')`).
/// - tustin: with h = 1/k and M = (I − h A)⁻¹: A_d = M (I + h A), B_d = 2h M B, C_d = C M,
///   D_d = D + h C M B (G_d(z) = G(k (z − 1)/(z + 1)) exactly).
/// The block exponentials are computed on the balanced system with B's columns scaled to A's
/// size, then transformed back: the result is in the original state coordinates.
/// `prewarp_rad_s` (tustin only; 0 = none) must satisfy 0 < ω < π/Ts.
/// InvalidInput if sys is discrete, Ts ≤ 0 or not finite, prewarp out of range or given for
/// another method, I − A·h singular (a pole of sys at s = k), or (zoh, foh) ‖A‖₁·Ts of the
/// balanced A above 1e-8/ε ≈ 4.5e7: the exponential's relative error grows like ε·‖A‖·Ts, and
/// past that bound the result would not keep 1e-8 (at Ts = 1e20, B would come out as 0).
StateSpace c2d(const StateSpace& sys, double Ts,
               DiscretizationMethod method = DiscretizationMethod::kZoh,
               double prewarp_rad_s = 0.0);

/// "zoh", "foh", "tustin" ↔ the enum; InvalidInput on any other name.
DiscretizationMethod discretization_method_from_string(std::string_view name);
std::string_view to_string(DiscretizationMethod method);

/// The sampled-data pieces of a hold over one interval Ts (used by c2d and lsim):
///   Φ = e^{A Ts},  Γ1 = ∫₀^Ts e^{Aσ} dσ B,  Γ2 = ∫₀^Ts e^{Aσ} (Ts − σ)/Ts dσ B (foh only).
/// Computed by one block matrix exponential (Van Loan 1978, "Computing integrals involving the
/// matrix exponential", IEEE TAC 23) in balanced coordinates; returned in the original ones.
/// InvalidInput when ‖A‖₁·Ts exceeds the bound above.
struct HoldMatrices {
  Matrix Phi, Gamma1, Gamma2;  ///< Gamma2 is empty unless first_order
};
HoldMatrices hold_matrices(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B,
                           double Ts, bool first_order);

}  // namespace maglev::lti
