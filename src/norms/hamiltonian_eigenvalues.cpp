#include "norms/hamiltonian_eigenvalues.h"

#include <algorithm>
#include <cmath>

extern "C" void dhseqr_(const char* job, const char* compz, const int* n, const int* ilo,
                        const int* ihi, double* h, const int* ldh, double* wr, double* wi,
                        double* z, const int* ldz, double* work, const int* lwork, int* info);

namespace maglev::norms::detail {

SquaredHamiltonianEigenvalues::SquaredHamiltonianEigenvalues(Eigen::Index n)
    : n_(n),
      W_(2 * n, 2 * n),
      h1_(n, n),
      t1_(n, n),
      t2_(n, n),
      work_(2 * n),
      wr_(static_cast<std::size_t>(n)),
      wi_(static_cast<std::size_t>(n)) {
  if (n == 0) return;
  const int ni = static_cast<int>(n), one = 1;
  double dummy = 0.0, wq = 0.0;
  int lwork = -1, info = 0;
  dhseqr_("E", "N", &ni, &one, &ni, h1_.data(), &ni, wr_.data(), wi_.data(), &dummy, &one, &wq,
          &lwork, &info);
  hwork_.resize(static_cast<std::size_t>(std::max(ni, static_cast<int>(wq))));
}

bool SquaredHamiltonianEigenvalues::compute(const Matrix& F, const Matrix& G, const Matrix& Q) {
  const Eigen::Index n = n_;
  if (n == 0) return true;
  // W = H² blockwise: W11 = F² + GQ, W12 = FG − (FG)ᵀ, W21 = QF − (QF)ᵀ, W22 = W11ᵀ.
  auto W11 = W_.topLeftCorner(n, n);
  W11.noalias() = F * F;
  W11.noalias() += G * Q;
  t1_.noalias() = F * G;
  W_.topRightCorner(n, n) = t1_ - t1_.transpose();
  t2_.noalias() = Q * F;
  W_.bottomLeftCorner(n, n) = t2_ - t2_.transpose();
  W_.bottomRightCorner(n, n) = W11.transpose();
  w_norm_ = W_.cwiseAbs().colwise().sum().maxCoeff();

  // PVL reduction: for each column j, a Householder diag(P, P) zeroes W21(j+2:n, j), a
  // symplectic Givens rotation in the (j+1, n+j+1) plane zeroes W21(j+1, j), and a Householder
  // diag(P, P) zeroes W11(j+2:n, j). Skew-symmetry of W21 then zeroes its row j as well.
  Vector essential;
  for (Eigen::Index j = 0; j + 1 < n; ++j) {
    const Eigen::Index len = n - j - 1;
    double tau = 0.0, beta = 0.0;
    auto apply_pair = [&](const Vector& ess, double t) {
      if (t == 0.0) return;
      for (Eigen::Index off : {Eigen::Index(0), n}) {
        W_.middleRows(off + j + 1, len).applyHouseholderOnTheLeft(ess, t, work_.data());
      }
      for (Eigen::Index off : {Eigen::Index(0), n}) {
        W_.middleCols(off + j + 1, len).applyHouseholderOnTheRight(ess, t, work_.data());
      }
    };
    if (len > 1) {
      essential.resize(len - 1);
      W_.col(j).segment(n + j + 1, len).makeHouseholder(essential, tau, beta);
      apply_pair(essential, tau);
    }
    {
      const Eigen::Index k = j + 1;
      const double a = W_(k, j), b = W_(n + k, j);
      if (b != 0.0) {
        const double r = std::hypot(a, b), c = a / r, s = b / r;
        // rows k and n+k: [c s; −s c]
        for (Eigen::Index col = 0; col < 2 * n; ++col) {
          const double x = W_(k, col), y = W_(n + k, col);
          W_(k, col) = c * x + s * y;
          W_(n + k, col) = -s * x + c * y;
        }
        for (Eigen::Index row = 0; row < 2 * n; ++row) {
          const double x = W_(row, k), y = W_(row, n + k);
          W_(row, k) = c * x + s * y;
          W_(row, n + k) = -s * x + c * y;
        }
      }
    }
    if (len > 1) {
      W_.col(j).segment(j + 1, len).makeHouseholder(essential, tau, beta);
      apply_pair(essential, tau);
    }
  }
  h1_ = W_.topLeftCorner(n, n);
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = j + 2; i < n; ++i) h1_(i, j) = 0.0;
  const int ni = static_cast<int>(n), one = 1, lwork = static_cast<int>(hwork_.size());
  double dummy = 0.0;
  int info = 0;
  dhseqr_("E", "N", &ni, &one, &ni, h1_.data(), &ni, wr_.data(), wi_.data(), &dummy, &one,
          hwork_.data(), &lwork, &info);
  return info == 0;
}

}  // namespace maglev::norms::detail
