#pragma once
/// @file Ordered real Schur and generalised (QZ) Schur forms: the invariant and deflating
/// subspaces of a chosen set of eigenvalues, the building block of every Riccati solver here.
///
/// Real Schur:        Uᵀ A U = T, U orthogonal, T upper quasi-triangular (1×1 and 2×2 blocks),
///                    the selected eigenvalues in the leading `selected` rows/columns of T, so
///                    that U(:, 0:selected) spans their invariant subspace.
/// Generalised Schur: Qᵀ A Z = S, Qᵀ E Z = T for the pencil A − λE, Q and Z orthogonal, S upper
///                    quasi-triangular, T upper triangular; Z(:, 0:selected) spans the right
///                    deflating subspace of the selected eigenvalues λ = α/β.
///
/// Method: LAPACK dgees (Francis QR) then dtrsen (Bai & Demmel swapping of diagonal blocks);
/// dgges (Moler–Stewart QZ) then dtgsen (Kågström's block swapping). References: Golub & Van
/// Loan, Matrix Computations, 4th ed., §7.5 and §7.7; Bai & Demmel, Linear Algebra Appl. 186
/// (1993) 73–95; Kågström & Poromaa, Numer. Algorithms 12 (1996) 369–407.
#include <functional>
#include <string>

#include "core/status.h"
#include "core/types.h"

namespace maglev::mateq {

/// Which eigenvalues are "stable": continuous time Re λ < 0, discrete time |λ| < 1.
enum class TimeDomain { kContinuous, kDiscrete };

/// True when λ is strictly inside the stable region of `domain` (Re λ < 0, or |λ| < 1).
bool is_stable_eigenvalue(Complex lambda, TimeDomain domain);

/// Chooses eigenvalues of a matrix. For a complex-conjugate pair, the pair is selected when
/// either member is (LAPACK's convention: a 2×2 block moves as a whole).
using EigenvalueSelector = std::function<bool(Complex lambda)>;

/// Chooses eigenvalues λ = (αr + i·αi)/β of a pencil; β = 0 is an infinite eigenvalue.
using PencilEigenvalueSelector = std::function<bool(double alphar, double alphai, double beta)>;

/// The selector of the stable region for a pencil (infinite eigenvalues never selected).
PencilEigenvalueSelector stable_pencil_selector(TimeDomain domain);

/// Result of ordered_schur: Uᵀ A U = T with the selected eigenvalues leading.
struct OrderedSchur {
  Status status = Status::kNumericalFailure;
  std::string message;
  Matrix U;                   ///< orthogonal Schur vectors
  Matrix T;                   ///< upper quasi-triangular Schur form
  ComplexVector eigenvalues;  ///< diagonal of T in order (selected ones first)
  Eigen::Index selected = 0;  ///< how many leading eigenvalues were selected
};

/// Ordered real Schur form of a square A, the stable eigenvalues of `domain` leading.
/// InvalidInput when A is not square or not finite; kNumericalFailure (with the LAPACK reason)
/// when QR does not converge or the reordering is ill-conditioned (dtrsen info = 1).
OrderedSchur ordered_schur(const Eigen::Ref<const Matrix>& A, TimeDomain domain);

/// The same with a caller-supplied selector.
OrderedSchur ordered_schur(const Eigen::Ref<const Matrix>& A, const EigenvalueSelector& select);

/// Result of ordered_qz: Qᵀ A Z = S, Qᵀ E Z = T for the pencil A − λE.
struct OrderedQZ {
  Status status = Status::kNumericalFailure;
  std::string message;
  Matrix S, T;                  ///< generalised Schur form (S quasi-triangular, T triangular)
  Matrix Q, Z;                  ///< orthogonal left and right Schur vectors
  Vector alphar, alphai, beta;  ///< λ_j = (alphar_j + i·alphai_j) / beta_j, in order
  ComplexVector eigenvalues;    ///< α/β; an infinite eigenvalue is (+Inf, 0)
  Eigen::Index selected = 0;    ///< how many leading eigenvalues were selected
};

/// Ordered generalised Schur form of A − λE, the finite stable eigenvalues of `domain` leading.
/// InvalidInput on shapes or non-finite entries; kNumericalFailure when QZ fails or dtgsen
/// cannot swap (info = 1).
OrderedQZ ordered_qz(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& E,
                     TimeDomain domain);

/// The same with a caller-supplied selector. With `left_vectors` false, Q is not accumulated
/// (left 0×0): about a third less work when only the right deflating subspace is needed.
OrderedQZ ordered_qz(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& E,
                     const PencilEigenvalueSelector& select, bool left_vectors = true);

}  // namespace maglev::mateq
