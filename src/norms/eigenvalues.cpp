#include "norms/eigenvalues.h"

#include "core/checks.h"
#include "norms/detail/lapack_eigen.h"

namespace maglev::norms {

std::optional<ComplexVector> eigenvalues(const Matrix& A) {
  demand(A.rows() == A.cols(), "eigenvalues", "the matrix is not square");
  demand(A.allFinite(), "eigenvalues", "the matrix has a NaN or infinite entry");
  detail::RealEigenvalues eig(A.rows());
  if (!eig.compute(A)) return std::nullopt;
  ComplexVector v(A.rows());
  for (Eigen::Index i = 0; i < A.rows(); ++i) v(i) = Complex(eig.real(i), eig.imag(i));
  return v;
}

}  // namespace maglev::norms
