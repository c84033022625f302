#pragma once
/// @file Lyapunov and Stein (discrete Lyapunov) equations by the Bartels–Stewart method.
///
///   continuous:  A X + X Aᵀ + Q = 0      unique solution ⇔ λi(A) + λj(A) ≠ 0 for all i, j
///   discrete:    A X Aᵀ − X + Q = 0      unique solution ⇔ λi(A)·λj(A) ≠ 1 for all i, j
///
/// Method: real Schur form A = U T Uᵀ (dgees), then the quasi-triangular equation for
/// Y = Uᵀ X U solved block by block (1×1 and 2×2 diagonal blocks), X = U Y Uᵀ; O(n³).
/// Continuous: LAPACK dtrsyl. Discrete: the column-block recursion of Barraud, IEEE TAC 22
/// (1977) 883–885 (as in Kitagawa, Int. J. Control 25 (1977) 745–753). Bartels & Stewart,
/// Comm. ACM 15 (1972) 820–826; Golub & Van Loan, Matrix Computations, 4th ed., §7.6.3.
#include <string>

#include "core/status.h"
#include "core/types.h"

namespace maglev::mateq {

/// |λi + λj| / max(|λi| + |λj|, ε‖A‖₁) (continuous) or |1 − λiλj| (discrete) at or below this
/// makes the equation singular: kAssumptionViolated. ≈ 10⁴·ε: a computed eigenvalue pair that
/// cancels exactly lands within a few ε·cond of it.
inline constexpr double kLyapunovSingularTolerance = 2.2e-12;

struct LyapunovResult {
  Status status = Status::kNumericalFailure;
  std::string message;
  Matrix X;
  /// continuous ‖AX + XAᵀ + Q‖_F / (2‖A‖_F‖X‖_F + ‖Q‖_F);
  /// discrete ‖AXAᵀ − X + Q‖_F / (‖A‖_F²‖X‖_F + ‖X‖_F + ‖Q‖_F).
  double relative_residual = 0.0;
};

/// Solves A X + X Aᵀ + Q = 0. InvalidInput on shapes (A n×n, Q n×n) or non-finite entries;
/// kAssumptionViolated naming the eigenvalue pair when λi + λj ≈ 0.
LyapunovResult solve_continuous_lyapunov(const Eigen::Ref<const Matrix>& A,
                                         const Eigen::Ref<const Matrix>& Q);

/// Solves A X Aᵀ − X + Q = 0. InvalidInput on shapes or non-finite entries;
/// kAssumptionViolated naming the eigenvalue pair when λiλj ≈ 1.
LyapunovResult solve_discrete_lyapunov(const Eigen::Ref<const Matrix>& A,
                                       const Eigen::Ref<const Matrix>& Q);

}  // namespace maglev::mateq
