#pragma once
/// @file The H2 norm of a continuous or discrete LTI system from a Gramian.
#include <string>

#include "core/status.h"
#include "lti/state_space.h"

namespace maglev::norms {

/// Result of h2_norm().
struct H2NormResult {
  /// kSolved (norm finite, or +inf for a continuous system with D ≠ 0), kAssumptionViolated
  /// (unstable: norm = +inf, the message says so), kNumericalFailure (the Lyapunov solver
  /// failed; the message carries its reason).
  Status status = Status::kNumericalFailure;
  std::string message;
  double norm = 0.0;
  bool stable = true;
  /// Relative residual of the Lyapunov equation solved (0 when none was needed).
  double relative_residual = 0.0;
};

/// ‖G‖₂ = ( (1/2π) ∫ trace G(jω)ᴴG(jω) dω )^{1/2} (continuous) or
/// ( (1/2π) ∫_{−π}^{π} trace G(e^{jθ})ᴴG(e^{jθ}) dθ )^{1/2} (discrete), i.e. the energy of the
/// impulse response. From the controllability Gramian P (Zhou, Doyle & Glover, "Robust and
/// Optimal Control", 1996, Lemma 4.6; §4.6 for the discrete case):
///   continuous:  A P + P Aᵀ + B Bᵀ = 0,     ‖G‖₂² = trace(C P Cᵀ)            (needs D = 0)
///   discrete:    A P Aᵀ − P + B Bᵀ = 0,     ‖G‖₂² = trace(C P Cᵀ + D Dᵀ).
/// Assumes stability (every pole in the open left half plane / inside the unit circle); an
/// unstable system has no finite H2 norm (kAssumptionViolated, +inf), and a stable continuous
/// system with D ≠ 0 has an infinite one (kSolved, +inf). The state coordinates are balanced
/// first (powers of 2), which leaves G unchanged.
H2NormResult h2_norm(const lti::StateSpace& sys);

}  // namespace maglev::norms
