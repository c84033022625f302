#include "mateq/lyapunov.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "core/checks.h"
#include "core/number_text.h"
#include "mateq/detail/lapack.h"
#include "mateq/detail/schur_equations.h"
#include "mateq/schur.h"

namespace maglev::mateq {

namespace detail {

namespace {

// Start index of each diagonal block of a quasi-triangular T (a 2×2 block where T(k+1, k) ≠ 0).
std::vector<Eigen::Index> block_starts(const Eigen::Ref<const Matrix>& T) {
  std::vector<Eigen::Index> s;
  const Eigen::Index n = T.rows();
  for (Eigen::Index k = 0; k < n;) {
    s.push_back(k);
    k += (k + 1 < n && T(k + 1, k) != 0.0) ? 2 : 1;
  }
  s.push_back(n);
  return s;
}

// Blocks of order ≤ 2 and their 4×4 Kronecker systems on the stack (no allocation in the
// O(n²) block loop).
using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 2, 2>;
using Small4 = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 4, 4>;
using SmallVec4 = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 4, 1>;

// T_II·Y·T_JJᵀ − Y = R for blocks of order ≤ 2: (T_JJ ⊗ T_II − I)·vec(Y) = vec(R).
bool solve_small_stein(const Small& Tii, const Small& Tjj, Eigen::Ref<Matrix> R) {
  const Eigen::Index bi = Tii.rows(), bj = Tjj.rows(), k = bi * bj;
  if (k == 1) {
    const double d = Tii(0, 0) * Tjj(0, 0) - 1.0;
    if (d == 0.0) return false;
    R(0, 0) /= d;
    return true;
  }
  Small4 K(k, k);
  for (Eigen::Index q = 0; q < bj; ++q)
    for (Eigen::Index p = 0; p < bj; ++p) K.block(q * bi, p * bi, bi, bi) = Tjj(q, p) * Tii;
  K -= Small4::Identity(k, k);
  SmallVec4 v(k);
  for (Eigen::Index q = 0; q < bj; ++q) v.segment(q * bi, bi) = R.col(q);
  // Partial pivoting: K = T_JJ ⊗ T_II − I is at most 4×4, where growth is bounded by 8; a
  // singular K shows up as a non-finite solution (FullPivLU's rank decision cost a third of
  // the Stein solve of a 60-state DARE).
  const Eigen::PartialPivLU<Small4> lu(K);
  const SmallVec4 y = lu.solve(v);
  if (!y.allFinite()) return false;
  for (Eigen::Index q = 0; q < bj; ++q) R.col(q) = y.segment(q * bi, bi);
  return true;
}

// T·Y·Tᵀ − Y = C, T upper quasi-triangular: column blocks J from the last, within each the row
// blocks I from the last. W accumulates Σ_{L≥J} Y_KL·T_JLᵀ for the current J so that every
// block needs one row panel of T times one column panel of W: O(n³) in all.
bool stein_upper(const Eigen::Ref<const Matrix>& T, Eigen::Ref<Matrix> C) {
  const Eigen::Index n = T.rows();
  const std::vector<Eigen::Index> s = block_starts(T);
  const std::size_t p = s.size() - 1;
  Matrix W(n, 2);
  for (std::size_t jb = p; jb-- > 0;) {
    const Eigen::Index j0 = s[jb], bj = s[jb + 1] - s[jb], jr = n - s[jb + 1];
    auto Wj = W.leftCols(bj);
    if (jr > 0)
      Wj.noalias() = C.rightCols(jr) * T.block(j0, s[jb + 1], bj, jr).transpose();
    else
      Wj.setZero();
    const Small Tjj = T.block(j0, j0, bj, bj);
    for (std::size_t ib = p; ib-- > 0;) {
      const Eigen::Index i0 = s[ib], bi = s[ib + 1] - s[ib];
      // C_IJ := C_IJ − Σ_{K≥I} T_IK·W_K; at this point W_I holds only the L > J part.
      C.block(i0, j0, bi, bj).noalias() -= T.block(i0, i0, bi, n - i0) * Wj.bottomRows(n - i0);
      const Small Tii = T.block(i0, i0, bi, bi);
      if (!solve_small_stein(Tii, Tjj, C.block(i0, j0, bi, bj))) return false;
      Wj.middleRows(i0, bi).noalias() += C.block(i0, j0, bi, bj) * Tjj.transpose();
    }
  }
  return true;
}

}  // namespace

bool solve_schur_continuous(const Eigen::Ref<const Matrix>& T, Eigen::Ref<Matrix> C,
                            bool transpose) {
  const int n = static_cast<int>(T.rows());
  if (n == 0) return true;
  const int isgn = 1, ldt = static_cast<int>(T.outerStride()),
            ldc = static_cast<int>(C.outerStride());
  double scale = 1.0;
  int info = 0;
  lapack::dtrsyl_(transpose ? "T" : "N", transpose ? "N" : "T", &isgn, &n, &n, T.data(), &ldt,
                  T.data(), &ldt, C.data(), &ldc, &scale, &info, 1, 1);
  if (info < 0) return false;
  if (scale != 1.0) C /= scale;  // dtrsyl solves for scale·C to avoid overflow
  return info == 0;
}

bool solve_schur_discrete(const Eigen::Ref<const Matrix>& T, Eigen::Ref<Matrix> C, bool transpose) {
  if (!transpose) return stein_upper(T, C);
  // Tᵀ Y T − Y = C: with the reversal P, T' = P·Tᵀ·P is again upper quasi-triangular and
  // T'·(PYP)·T'ᵀ − PYP = PCP.
  const Matrix Tr = T.transpose().reverse();
  Matrix Cr = C.reverse();
  if (!stein_upper(Tr, Cr)) return false;
  C = Cr.reverse();
  return true;
}

}  // namespace detail

namespace {

std::string eig_string(Complex l) {
  // "%.6g%+.6gi": the imaginary part always signed
  return significant_text(l.real(), 6) + (std::signbit(l.imag()) ? "" : "+") +
         significant_text(l.imag(), 6) + "i";
}

LyapunovResult solve_lyapunov(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& Q,
                              bool discrete) {
  const char* where = discrete ? "solve_discrete_lyapunov" : "solve_continuous_lyapunov";
  demand_square(A, where, "A");
  demand_shape(Q, A.rows(), A.rows(), where, "Q");
  demand_finite(A, where, "A");
  demand_finite(Q, where, "Q");
  LyapunovResult r;
  const Eigen::Index n = A.rows();
  if (n == 0) {
    r.X = Matrix(0, 0);
    r.status = Status::kSolved;
    return r;
  }
  const OrderedSchur s = ordered_schur(A, [](Complex) { return false; });
  if (s.status != Status::kSolved) {
    r.status = s.status;
    r.message = s.message;
    return r;
  }
  const double anorm = A.cwiseAbs().colwise().sum().maxCoeff();
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = i; j < n; ++j) {
      const Complex li = s.eigenvalues[i], lj = s.eigenvalues[j];
      // Continuous: relative to the pair's own size (floored at ε‖A‖, the accuracy of a computed
      // eigenvalue), so that a badly scaled A with modest eigenvalues is not refused.
      const double size = std::max(std::abs(li) + std::abs(lj), kEps * anorm);
      const double d =
          discrete ? std::abs(1.0 - li * lj) : (size > 0 ? std::abs(li + lj) / size : 0.0);
      if (d <= kLyapunovSingularTolerance) {
        r.status = Status::kAssumptionViolated;
        r.message =
            std::string(discrete ? "eigenvalues with product 1: " : "eigenvalues summing to 0: ") +
            eig_string(li) + " and " + eig_string(lj) +
            ": the equation is singular (no unique solution)";
        return r;
      }
    }
  }
  Matrix Y = -(s.U.transpose() * Q * s.U);
  const bool ok = discrete ? detail::solve_schur_discrete(s.T, Y, false)
                           : detail::solve_schur_continuous(s.T, Y, false);
  r.X = s.U * Y * s.U.transpose();
  if (!r.X.allFinite()) {
    r.status = Status::kNumericalFailure;
    r.message = std::string(where) + ": the solution is not finite";
    return r;
  }
  const double xn = r.X.norm(), an = A.norm(), qn = Q.norm();
  if (discrete) {
    const Matrix res = A * r.X * A.transpose() - r.X + Q;
    const double den = an * an * xn + xn + qn;
    r.relative_residual = den > 0 ? res.norm() / den : 0.0;
  } else {
    const Matrix res = A * r.X + r.X * A.transpose() + Q;
    const double den = 2 * an * xn + qn;
    r.relative_residual = den > 0 ? res.norm() / den : 0.0;
  }
  r.status = ok ? Status::kSolved : Status::kSolvedInaccurately;
  if (!ok) r.message = "close eigenvalues were perturbed to solve the triangular equation";
  return r;
}

}  // namespace

LyapunovResult solve_continuous_lyapunov(const Eigen::Ref<const Matrix>& A,
                                         const Eigen::Ref<const Matrix>& Q) {
  return solve_lyapunov(A, Q, false);
}

LyapunovResult solve_discrete_lyapunov(const Eigen::Ref<const Matrix>& A,
                                       const Eigen::Ref<const Matrix>& Q) {
  return solve_lyapunov(A, Q, true);
}

}  // namespace maglev::mateq
