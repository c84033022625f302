#include "norms/detail/lapack_eigen.h"

#include <algorithm>
#include <limits>

#include "mateq/francis_qr.h"

extern "C" {
void dhseqr_(const char* job, const char* compz, const int* n, const int* ilo, const int* ihi,
             double* h, const int* ldh, double* wr, double* wi, double* z, const int* ldz,
             double* work, const int* lwork, int* info);
void dlahqr_(const int* wantt, const int* wantz, const int* n, const int* ilo, const int* ihi,
             double* h, const int* ldh, double* wr, double* wi, const int* iloz, const int* ihiz,
             double* z, const int* ldz, int* info);
void dgebal_(const char* job, const int* n, double* a, const int* lda, int* ilo, int* ihi,
             double* scale, int* info);
void dggev_(const char* jobvl, const char* jobvr, const int* n, double* a, const int* lda,
            double* b, const int* ldb, double* alphar, double* alphai, double* beta, double* vl,
            const int* ldvl, double* vr, const int* ldvr, double* work, const int* lwork,
            int* info);
}

namespace maglev::norms::detail {

ComplexVector hessenberg_eigenvalues(const Matrix& H) {
  Matrix scratch;
  std::vector<double> work;
  return hessenberg_eigenvalues(H, scratch, work);
}

bool hessenberg_eigenvalues_in_place(int n, double* h, double* wr, double* wi,
                                     std::vector<double>& work) {
  if (n == 0) return true;
  // Below kFrancisMaxOrder the same double-shift iteration without LAPACK's per-step calls;
  // LAPACK's on the (similar, still Hessenberg) matrix it leaves if it does not converge.
  if (n < mateq::kFrancisMaxOrder && mateq::francis_qr(n, h, wr, wi, false)) return true;
  // dhseqr's NL: below it dhseqr takes dlahqr's result as final, failure included.
  constexpr int kDhseqrNl = 49;
  const int one = 1, no = 0;
  double zdummy = 0.0;
  int info = 0;
  if (n < kDhseqrNl) {
    dlahqr_(&no, &no, &n, &one, &n, h, &n, wr, wi, &one, &one, &zdummy, &one, &info);
    return info == 0;
  }
  if (work.size() < static_cast<std::size_t>(n)) {
    double wq = 0.0;
    int lwork = -1;
    dhseqr_("E", "N", &n, &one, &n, h, &n, wr, wi, &zdummy, &one, &wq, &lwork, &info);
    work.resize(static_cast<std::size_t>(std::max(n, static_cast<int>(wq))));
  }
  const int lwork = static_cast<int>(work.size());
  dhseqr_("E", "N", &n, &one, &n, h, &n, wr, wi, &zdummy, &one, work.data(), &lwork, &info);
  return info == 0;
}

ComplexVector hessenberg_eigenvalues(const Matrix& H, Matrix& h, std::vector<double>& work) {
  const int n = static_cast<int>(H.rows());
  if (n == 0) return ComplexVector(0);
  h = H;
  Vector wr(n), wi(n);
  if (!hessenberg_eigenvalues_in_place(n, h.data(), wr.data(), wi.data(), work))
    return ComplexVector(0);
  ComplexVector ev(n);
  for (int i = 0; i < n; ++i) ev(i) = Complex(wr(i), wi(i));
  return ev;
}

RealEigenvalues::RealEigenvalues(Eigen::Index n)
    : n_(static_cast<int>(n)),
      a_(n, n),
      wr_(static_cast<std::size_t>(n)),
      wi_(static_cast<std::size_t>(n)),
      scale_(static_cast<std::size_t>(n)),
      hd_(n) {}

bool RealEigenvalues::compute(const Matrix& A) {
  if (n_ == 0) return true;
  a_ = A;
  // dgeev's steps without its vectors: LAPACK's balancing (permutation and scaling), a
  // Hessenberg reduction (Eigen's: Householder as dgehrd, 1.5–2.5 times faster than the reference
  // LAPACK's at orders 8 to 120), then hessenberg_eigenvalues_in_place (below kFrancisMaxOrder
  // mateq::francis_qr, without dhseqr's per-call parameter queries).
  int ilo = 1, ihi = n_, info = 0;
  dgebal_("B", &n_, a_.data(), &n_, &ilo, &ihi, scale_.data(), &info);
  if (info != 0) return false;
  hd_.compute(a_);
  a_ = hd_.matrixH();
  return hessenberg_eigenvalues_in_place(n_, a_.data(), wr_.data(), wi_.data(), work_);
}

GeneralizedEigenvalues::GeneralizedEigenvalues(Eigen::Index n) { resize(n); }

void GeneralizedEigenvalues::resize(Eigen::Index n) {
  if (static_cast<int>(n) == n_) return;
  n_ = static_cast<int>(n);
  a_.resize(n, n);
  b_.resize(n, n);
  ar_.assign(static_cast<std::size_t>(n), 0.0);
  ai_.assign(static_cast<std::size_t>(n), 0.0);
  beta_.assign(static_cast<std::size_t>(n), 0.0);
  if (n_ == 0) return;
  const int one = 1;
  double dummy = 0.0, wq = 0.0;
  int lwork = -1, info = 0;
  dggev_("N", "N", &n_, a_.data(), &n_, b_.data(), &n_, ar_.data(), ai_.data(), beta_.data(),
         &dummy, &one, &dummy, &one, &wq, &lwork, &info);
  work_.resize(static_cast<std::size_t>(std::max(8 * n_, static_cast<int>(wq))));
}

bool GeneralizedEigenvalues::compute(const Matrix& A, const Matrix& B) {
  resize(A.rows());
  if (n_ == 0) return true;
  a_ = A;
  b_ = B;
  const int one = 1;
  const int lwork = static_cast<int>(work_.size());
  double dummy = 0.0;
  int info = 0;
  dggev_("N", "N", &n_, a_.data(), &n_, b_.data(), &n_, ar_.data(), ai_.data(), beta_.data(),
         &dummy, &one, &dummy, &one, work_.data(), &lwork, &info);
  return info == 0;
}

Complex GeneralizedEigenvalues::eigenvalue(Eigen::Index i) const {
  const auto k = static_cast<std::size_t>(i);
  if (beta_[k] == 0.0) return Complex(std::numeric_limits<double>::infinity(), 0.0);
  return Complex(ar_[k] / beta_[k], ai_[k] / beta_[k]);
}

}  // namespace maglev::norms::detail
