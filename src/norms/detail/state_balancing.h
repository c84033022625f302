#pragma once
/// @file Diagonal scaling of the state coordinates of (A, B, C) (internal to the norms layer).
#include "core/types.h"

namespace maglev::norms::detail {

/// Ã = T⁻¹AT, B̃ = T⁻¹B, C̃ = CT with T = diag(scaling), powers of 2 (exact in floating point).
struct BalancedStates {
  Matrix A, B, C;
  Vector scaling;
};

/// Balances the system matrix [A B; C 0] by state scaling only, so that for every state i the
/// 1-norms of column i of [A; C] and row i of [A B] (diagonal excluded) are about equal: the
/// transfer function is unchanged and the eigenvalue problems built from it are better
/// conditioned. Osborne's iteration with radix 2 as in LAPACK's dgebal and SLICOT's TB01ID
/// (Parlett & Reinsch, Numer. Math. 13 (1969) 293–304).
BalancedStates balance_states(const Matrix& A, const Matrix& B, const Matrix& C);
/// The same into `out`, whose storage is reused when the shapes repeat.
void balance_states(const Matrix& A, const Matrix& B, const Matrix& C, BalancedStates& out);

}  // namespace maglev::norms::detail
