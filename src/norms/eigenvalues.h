#pragma once
/// @file Eigenvalues of a real square matrix through LAPACK (dgeev without vectors: balancing,
/// blocked Hessenberg reduction, multishift QR with aggressive early deflation). At order 120
/// about twice as fast as Eigen's EigenSolver (unblocked); used where a synthesis step needs the
/// poles of a closed loop of twice the plant's order.
#include <optional>

#include "core/types.h"

namespace maglev::norms {

/// The eigenvalues of A, complex pairs adjacent (positive imaginary part first); nullopt when
/// the QR iteration did not converge. InvalidInput when A is not square or not finite.
std::optional<ComplexVector> eigenvalues(const Matrix& A);

}  // namespace maglev::norms
