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
  /// min |Re λ(H)| / ‖H‖ (of the scaled H): how far the spectrum stays from the imaginary axis.
  double axis_distance = std::numeric_limits<double>::quiet_NaN();
  /// Absolute accuracy floor of X: what rounding in the orthonormal Schur basis amounts to in X's
  /// units (entries of X below it are noise; used by the X ⪰ 0 test).
  double noise_floor = 0.0;
};

/// The stabilising X of AᵀX + XA − XGX + Q = 0, or ok = false naming why it does not exist.
HamiltonianSolution stabilizing_riccati(const Matrix& A, const Matrix& G, const Matrix& Q);

}  // namespace maglev::synthesis
