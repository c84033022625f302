#pragma once
/// @file Internal to src/mateq: the quasi-triangular Lyapunov and Stein equations on a real
/// Schur form, the core of lyapunov.cpp (Bartels–Stewart) that riccati.cpp's condition estimate
/// and residual correction reuse. Implemented in lyapunov.cpp.
#include "core/types.h"

namespace maglev::mateq::detail {

/// On an upper quasi-triangular T (real Schur form), solves in place
///   continuous, transpose = false:  T Y + Y Tᵀ = C;   transpose = true: Tᵀ Y + Y T = C;
///   discrete,   transpose = false:  T Y Tᵀ − Y = C;   transpose = true: Tᵀ Y T − Y = C.
/// Returns false when a diagonal block equation is singular. O(n³).
bool solve_schur_continuous(const Eigen::Ref<const Matrix>& T, Eigen::Ref<Matrix> C,
                            bool transpose);
bool solve_schur_discrete(const Eigen::Ref<const Matrix>& T, Eigen::Ref<Matrix> C, bool transpose);

}  // namespace maglev::mateq::detail
