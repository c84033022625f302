#pragma once
/// @file Eigenvalues of a real square matrix: LAPACK's balancing (dgeev's first step), Eigen's
/// Hessenberg reduction, then the double-shift QR of mateq::francis_qr below
/// mateq::kFrancisMaxOrder (without LAPACK's per-step calls) and LAPACK's dhseqr from there. Used where a synthesis step needs the poles of a closed loop of twice the plant's
/// order.
#include <optional>

#include "core/types.h"

namespace maglev::norms {

/// The eigenvalues of A, complex pairs adjacent (positive imaginary part first); nullopt when
/// the QR iteration did not converge. InvalidInput when A is not square or not finite.
std::optional<ComplexVector> eigenvalues(const Matrix& A);

}  // namespace maglev::norms
