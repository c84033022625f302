#pragma once
/// @file The Riccati step of H∞ synthesis: the stabilising solution of
///
///   AᵀX + XA − X G X + Q = 0,   G = Gᵀ, Q = Qᵀ (both possibly indefinite),
///
/// from the stable invariant subspace of the Hamiltonian H = [A −G; −Q −Aᵀ], with the checks that
/// make it a certificate: no eigenvalue of H within a scaled distance of the imaginary axis, a
/// well-conditioned U11 in [U11; U21] and a Lagrangian stable subspace (U11ᵀU21 symmetric).
/// H is first scaled symplectically, [A −G/s; −sQ −Aᵀ] (X → sX), with s balancing ‖G‖ and ‖Q‖:
/// without it ‖H‖ grows like γ⁻² as γ → 0 and genuine eigenvalues look as if on the axis.
/// Reference: Laub, IEEE TAC 24 (1979); Zhou, Doyle & Glover (1996) §13.2 (dom(Ric)); the
/// scaling of SLICOT SB02MD (SCAL = 'G').
#include <limits>
#include <string>

#include "core/types.h"

namespace maglev::synthesis {

struct HamiltonianSolution {
  bool ok = false;
  std::string why;  ///< when not ok: which check failed
  Matrix X;
  /// The stable subspace itself, [U1; U2] with X = U2 U1⁻¹ (of the unscaled H), and the Schur
  /// block T with H [U1; U2] = [U1; U2] T: the controller is built from these without forming
  /// U1⁻¹, which is what keeps it accurate as X blows up near the optimum.
  Matrix U1, U2, T;
  /// min |Re λ(H)| / ‖H‖ (of the scaled H): how far the spectrum stays from the imaginary axis.
  double axis_distance = std::numeric_limits<double>::quiet_NaN();
  /// A signed, smooth measure of the distance to the axis for the γ-iteration's secant step:
  /// +axis_distance² when no eigenvalue is on the axis, −(half the smallest gap between axis
  /// eigenvalues, relative to ‖H‖)² when some are. Two eigenvalues that meet on the axis at γ*
  /// move as ±√(c(γ − γ*)), so this is linear in γ across γ* with one slope.
  double signed_axis_measure = std::numeric_limits<double>::quiet_NaN();
  /// Absolute accuracy floor of X: what rounding in the orthonormal Schur basis amounts to in X's
  /// units (entries of X below it are noise; used by the X ⪰ 0 test).
  double noise_floor = 0.0;
};

/// The stabilising X of AᵀX + XA − XGX + Q = 0, or ok = false naming why it does not exist.
HamiltonianSolution stabilizing_riccati(const Matrix& A, const Matrix& G, const Matrix& Q);

}  // namespace maglev::synthesis
