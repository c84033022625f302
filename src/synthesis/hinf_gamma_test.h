#pragma once
/// @file Step 3 of H∞ synthesis: the feasibility test at one γ, and step 4, the central
/// controller at a feasible γ. Both work on a normalised plant (synthesis/hinf_normalization.h:
/// D12 = [0; I], D21 = [0 I], D22 = 0) and allow D11 ≠ 0.
///
/// With D1• = [D11 D12], D•1 = [D11; D21], B = [B1 B2], C = [C1; C2] and
///   R = D1•ᵀD1• − diag(γ²I, 0),   R̃ = D•1 D•1ᵀ − diag(γ²I, 0),
/// X solves  AᵀX + XA − (XB + C1ᵀD1•) R⁻¹ (BᵀX + D1•ᵀC1) + C1ᵀC1 = 0   (stabilising)
/// Y solves  AY + YAᵀ − (YCᵀ + B1D•1ᵀ) R̃⁻¹ (CY + D•1B1ᵀ) + B1B1ᵀ = 0  (stabilising),
/// i.e. X = Ric(H∞), Y = Ric(J∞) of Zhou, Doyle & Glover (1996) §17.1. A stabilising controller
/// with ‖F_l(P, K)‖∞ < γ exists if and only if
///   (a) γ > max(σ̄[D1111 D1112], σ̄[D1111ᵀ D1121ᵀ])   (the Parrott bound),
///   (b) H∞ has no eigenvalue on the imaginary axis and a stabilising X exists, X ⪰ 0,
///   (c) the same for J∞ and Y ⪰ 0,
///   (d) ρ(XY) < γ².
/// Reference: Glover & Doyle, Systems & Control Letters 11 (1988) 167–172, Theorem 3; Zhou,
/// Doyle & Glover (1996) Theorem 17.1; Doyle, Glover, Khargonekar & Francis, IEEE TAC 34 (1989).
#include <string>

#include "core/types.h"
#include "lti/state_space.h"
#include "synthesis/generalized_plant.h"

namespace maglev::synthesis {

/// Which of (a)–(d) a γ fails.
enum class GammaFailure {
  kNone,
  kParrott,        ///< (a) γ at or below the Parrott bound (R or R̃ has the wrong inertia)
  kXHamiltonian,   ///< (b) H∞ has imaginary-axis eigenvalues or no stabilising X
  kXIndefinite,    ///< (b) X is not positive semidefinite
  kYHamiltonian,   ///< (c) J∞ has imaginary-axis eigenvalues or no stabilising Y
  kYIndefinite,    ///< (c) Y is not positive semidefinite
  kCoupling,       ///< (d) ρ(XY) ≥ γ²
};

std::string_view to_string(GammaFailure f);

struct GammaTest {
  double gamma = 0.0;
  GammaFailure failure = GammaFailure::kNone;
  std::string message;
  Matrix X, Y;  ///< when (b)/(c) passed
  Matrix F;     ///< −R⁻¹(D1•ᵀC1 + BᵀX), (nw + nu)×n
  Matrix L;     ///< −(B1D•1ᵀ + YCᵀ)R̃⁻¹, n×(nz + ny)
  /// ρ(XY)/γ² when X and Y exist (the coupling margin, < 1 when feasible), else NaN.
  double coupling = std::numeric_limits<double>::quiet_NaN();
  bool feasible() const { return failure == GammaFailure::kNone; }
};

/// max(σ̄[D1111 D1112], σ̄[D1111ᵀ D1121ᵀ]) for a normalised plant: no γ at or below it is
/// feasible. Zhou, Doyle & Glover (1996) Theorem 17.1 (the Parrott condition).
double parrott_bound(const GeneralizedPlant& normalized);

/// Conditions (a)–(d) at γ on a normalised plant; stops at the first that fails.
GammaTest test_gamma(const GeneralizedPlant& normalized, double gamma);

/// The central controller (Q = 0) of Zhou, Doyle & Glover (1996) Theorem 17.1 at a γ that passed
/// test_gamma. With Z = (I − γ⁻²YX)⁻¹, F = [F11; F12; F2], L = [L11 L12 L2] partitioned as
/// (nw − ny, ny, nu) rows and (nz − nu, nu, ny) columns:
///   D̂11 = −D1121 D1111ᵀ(γ²I − D1111 D1111ᵀ)⁻¹ D1112 − D1122,
///   B̂1 = −Z L2 + Z (B2 + L12) D̂11,  Ĉ1 = F2 − D̂11 (C2 + F12),
///   Â = A + B F − B̂1 (C2 + F12),
///   K = [Â B̂1; Ĉ1 D̂11]   (u = K y).
lti::StateSpace central_controller(const GeneralizedPlant& normalized, const GammaTest& test);

}  // namespace maglev::synthesis
