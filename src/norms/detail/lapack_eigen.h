#pragma once
/// @file Eigenvalues only, through mateq::francis_qr or LAPACK with preallocated workspace
/// (internal to the norms layer): the level-set iteration computes one such set per iteration.
#include <vector>

#include <Eigen/Eigenvalues>

#include "core/types.h"

namespace maglev::norms::detail {

/// Eigenvalues (wr, wi: n each) of the upper Hessenberg n×n matrix h (column-major, leading
/// dimension n; overwritten). Below kFrancisMaxOrder by mateq::francis_qr (the double-shift QR
/// of LAPACK's dlahqr, without its per-step LAPACK calls); from that order, or if it does not
/// converge, by LAPACK: below order 49 dlahqr directly (dhseqr's NL, below which dhseqr takes
/// dlahqr's result as final; called directly, which skips dhseqr's ilaenv parameter queries),
/// dhseqr (job 'E') from order 49, with `work` its workspace, sized on first use. False when
/// the QR iteration failed.
bool hessenberg_eigenvalues_in_place(int n, double* h, double* wr, double* wi,
                                     std::vector<double>& work);

/// Eigenvalues of an upper Hessenberg matrix (hessenberg_eigenvalues_in_place); empty on failure.
ComplexVector hessenberg_eigenvalues(const Matrix& H);
/// The same with caller-kept scratch (copy of H, LAPACK workspace), reused between calls.
ComplexVector hessenberg_eigenvalues(const Matrix& H, Matrix& scratch, std::vector<double>& work);

/// Eigenvalues of a real square matrix of a fixed order: dgeev's steps without vectors (LAPACK's
/// balancing, a Hessenberg reduction, then hessenberg_eigenvalues_in_place).
class RealEigenvalues {
 public:
  explicit RealEigenvalues(Eigen::Index n);
  /// False when the QR iteration failed; `A` is copied, not modified.
  bool compute(const Matrix& A);
  double real(Eigen::Index i) const { return wr_[static_cast<std::size_t>(i)]; }
  double imag(Eigen::Index i) const { return wi_[static_cast<std::size_t>(i)]; }

 private:
  int n_;
  Matrix a_;
  std::vector<double> wr_, wi_, scale_, work_;
  Eigen::HessenbergDecomposition<Matrix> hd_;
};

/// Generalised eigenvalues of a real pencil A − λB of a fixed order (LAPACK dggev without
/// vectors: QZ). Infinite eigenvalues (β = 0) come back as (inf, 0).
class GeneralizedEigenvalues {
 public:
  explicit GeneralizedEigenvalues(Eigen::Index n = 0);
  /// Sizes the buffers for order n (no allocation when n is unchanged).
  void resize(Eigen::Index n);
  bool compute(const Matrix& A, const Matrix& B);
  Complex eigenvalue(Eigen::Index i) const;

 private:
  int n_ = -1;
  Matrix a_, b_;
  std::vector<double> ar_, ai_, beta_, work_;
};

}  // namespace maglev::norms::detail
