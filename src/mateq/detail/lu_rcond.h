#pragma once
/// @file Private to src/mateq: the reciprocal 1-norm condition number of a matrix from its
/// Eigen LU factors by LAPACK dgecon. (Eigen's own PartialPivLU::rcond() returns 1 for an
/// exactly singular matrix: an infinite solve defeats its estimator.)
#include "core/types.h"

namespace maglev::mateq::detail {

/// 0 when a pivot is exactly zero or not finite; else dgecon's estimate of 1/(‖M‖₁‖M⁻¹‖₁).
double rcond_1(const Eigen::PartialPivLU<Matrix>& lu, double norm1_of_matrix);

/// ‖M‖₁ (maximum column sum); 0 for an empty matrix.
double norm_1(const Eigen::Ref<const Matrix>& M);

}  // namespace maglev::mateq::detail
