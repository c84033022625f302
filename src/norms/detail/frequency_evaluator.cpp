#include "norms/detail/frequency_evaluator.h"

#include <cmath>
#include <complex>
#include <limits>

#include <Eigen/LU>

#include "core/power_of_two_scaling.h"
#include "mateq/francis_qr.h"

namespace maglev::norms::detail {

namespace {
// sigma_max_refined: the Hessenberg refinement is accepted, from its second step on, when a
// correction is at rounding level (relative to X), or when the corrections contract and the error
// left, estimated as the next correction c_k·(c_k/c_{k−1}) of a linearly converging iteration,
// is below kRefinedAccuracy. At most kMaxRefinementSteps steps (each O(n²·m), against the
// dense refinement's O(n³)); a ratio c_k/c_{k−1} of kMaxContraction or more ends them early.
constexpr double kRefinedLevel = 1e-14;
constexpr double kRefinedAccuracy = 1e-12;
constexpr int kMaxRefinementSteps = 8;
constexpr double kMaxContraction = 0.5;
// a / b by Smith's algorithm (Smith, CACM 5(8), 1962): scaled by the larger part of b, so no
// overflow or underflow for any finite b ≠ 0, without libgcc's __divdc3 (which also sorts out
// infinite and NaN operands, which a finite elimination never has; its cost was 3 % of a
// 4-state norm).
inline Complex divide(Complex a, Complex b) {
  const double br = b.real(), bi = b.imag();
  if (std::abs(br) >= std::abs(bi)) {
    const double r = bi / br, d = br + bi * r;
    return {(a.real() + a.imag() * r) / d, (a.imag() - a.real() * r) / d};
  }
  const double r = br / bi, d = bi + br * r;
  return {(a.real() * r + a.imag()) / d, (a.imag() * r - a.real()) / d};
}
}  // namespace

namespace {
double sigma_max_in_range(const ComplexMatrix& G) {
  if (G.rows() == 1 || G.cols() == 1) return G.norm();
  if (G.rows() == 2 || G.cols() == 2) {
    // λ_max of the 2×2 Hermitian W = G Gᴴ (or Gᴴ G) in closed form: (a + d)/2 + √(((a − d)/2)² +
    // |b|²), every term a sum of squares, so no cancellation.
    double a = 0.0, d = 0.0, b = 0.0;
    if (G.rows() == 2) {
      a = G.row(0).squaredNorm();
      d = G.row(1).squaredNorm();
      b = std::abs(G.row(0).dot(G.row(1)));
    } else {
      a = G.col(0).squaredNorm();
      d = G.col(1).squaredNorm();
      b = std::abs(G.col(0).dot(G.col(1)));
    }
    // √(x² + b²) directly, not std::hypot (whose care costs more than the rest of a 2×2 σ̄):
    // sigma_max's scaling keeps these squares of squares in range.
    const double x = 0.5 * (a - d);
    return std::sqrt(0.5 * (a + d) + std::sqrt(x * x + b * b));
  }
  if (G.rows() <= G.cols()) {
    // σ̄² = λ_max(G Gᴴ): a small Hermitian eigenproblem is cheaper than an SVD.
    const ComplexMatrix W = G * G.adjoint();
    Eigen::SelfAdjointEigenSolver<ComplexMatrix> es(W, Eigen::EigenvaluesOnly);
    return std::sqrt(std::max(0.0, es.eigenvalues().maxCoeff()));
  }
  const ComplexMatrix W = G.adjoint() * G;
  Eigen::SelfAdjointEigenSolver<ComplexMatrix> es(W, Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(0.0, es.eigenvalues().maxCoeff()));
}
}  // namespace

double sigma_max(const ComplexMatrix& G) {
  if (G.size() == 0) return 0.0;
  // The forms above square the entries, the 2×2 one twice: beyond 1e75 (or below 1e-75) the
  // squares of squares leave double's range (√√DBL_MAX ≈ 1.2e77), so G is scaled by a power of
  // 2 (exactly, the same σ̄ bit for bit) to an entry of at most 1 first.
  constexpr double kSquaresInRange = 1e75;
  const int e = rescaling_exponent(G.cwiseAbs().maxCoeff(), kSquaresInRange);
  if (e == 0) return sigma_max_in_range(G);
  return std::ldexp(sigma_max_in_range(times_power_of_2(G, -e)), e);
}

FrequencyEvaluator::FrequencyEvaluator(const Matrix& A, const Matrix& B, const Matrix& C,
                                       const Matrix& D, bool discrete) {
  reset(A, B, C, D, discrete);
}

void FrequencyEvaluator::reset(const Matrix& A, const Matrix& B, const Matrix& C, const Matrix& D,
                               bool discrete) {
  discrete_ = discrete;
  refined_ = false;
  schur_ = false;
  hessenberg_refinement_failed_ = false;
  Dr_ = D;
  A_ = A;
  B_ = B;
  C_ = C;
  const auto n = A.rows();
  if (n > 0) {
    hd_.compute(A);
    H_ = hd_.matrixH();
    // Q's reflectors applied with a kept workspace (HouseholderSequence's workspace overloads,
    // which its operator forms call with a fresh allocation each).
    Bq_ = B;
    hd_.matrixQ().adjoint().applyThisOnTheLeft(Bq_, house_work_);
    Cq_ = C;
    hd_.matrixQ().applyThisOnTheRight(Cq_, house_work_);
    hd_.matrixQ().evalTo(Q_, house_work_);
  } else {
    H_.resize(0, 0);
    Bq_.resize(0, D.cols());
    Cq_.resize(D.rows(), 0);
  }
  Bqc_ = Bq_.cast<Complex>();
  Cqc_ = Cq_.cast<Complex>();
  Dc_ = D.cast<Complex>();
  M_.resize(n, n);
  X_.resize(n, D.cols());
  G_.resize(D.rows(), D.cols());
  Al_ = A.cast<long double>();
  Bl_ = B.cast<long double>();
  Cl_ = C.cast<long double>();
  swapped_.assign(static_cast<std::size_t>(n), 0);
  mult_.resize(n);
}

namespace {

using LongMatrix = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;

// sigma_max_refined with A, B, C also in long double (Al, Bl, Cl). A, B, C are real, so the
// residual B − (zI − A)X = B − zX + AX is formed on the real and imaginary parts of X apart:
// two real long-double products with A where a complex one costs four, and no complex copy of
// zI − A in long double.
double dense_refined(const Matrix& A, const LongMatrix& Al, const LongMatrix& Bl,
                     const LongMatrix& Cl, const ComplexMatrix& D, Complex z) {
  ComplexMatrix M = -A.cast<Complex>();
  M.diagonal().array() += z;
  const Eigen::PartialPivLU<ComplexMatrix> lu(M);
  // Exactly singular (z a pole): a zero pivot. (Not lu.rcond() > 0: its estimate of ‖(zI − A)⁻¹‖
  // costs more than the factorisation; a pivot too small for a finite X shows as a non-finite G.)
  if (!(lu.matrixLU().diagonal().cwiseAbs().minCoeff() > 0.0))
    return std::numeric_limits<double>::infinity();
  const ComplexMatrix X = lu.solve(Bl.cast<double>().cast<Complex>());
  LongMatrix Xr = X.real().cast<long double>(), Xi = X.imag().cast<long double>(), Rr, Ri;
  const long double zr = z.real(), zi = z.imag();
  ComplexMatrix Rd(X.rows(), X.cols());
  for (int step = 0; step < 2; ++step) {
    Rr.noalias() = Al * Xr;
    Rr += Bl - zr * Xr + zi * Xi;
    Ri.noalias() = Al * Xi;
    Ri -= zr * Xi + zi * Xr;
    Rd.real() = Rr.cast<double>();
    Rd.imag() = Ri.cast<double>();
    const ComplexMatrix dX = lu.solve(Rd);
    Xr += dX.real().cast<long double>();
    Xi += dX.imag().cast<long double>();
  }
  ComplexMatrix G(D.rows(), D.cols());
  G.real() = (Cl * Xr).cast<double>();
  G.imag() = (Cl * Xi).cast<double>();
  G += D;
  if (!G.allFinite()) return std::numeric_limits<double>::infinity();
  return sigma_max(G);
}

}  // namespace

double sigma_max_refined(const Matrix& A, const Matrix& B, const Matrix& C, const ComplexMatrix& D,
                         Complex z) {
  if (A.rows() == 0) return sigma_max(D);
  return dense_refined(A, A.cast<long double>(), B.cast<long double>(), C.cast<long double>(), D,
                       z);
}

double FrequencyEvaluator::sigma_max_refined(double w) {
  const auto n = H_.rows();
  if ((!discrete_ && std::isinf(w)) || n == 0) return detail::sigma_max(Dc_);
  const Complex z = discrete_ ? std::polar(1.0, w) : Complex(0.0, w);
  // A's grading defeated the Hessenberg refinement at an earlier frequency: it does so at most
  // others too (chain16's certificate: 93 readings in a row on one closed loop), so the dense
  // refinement comes first instead of after the Hessenberg steps it would waste.
  if (hessenberg_refinement_failed_) return dense_refined(A_, Al_, Bl_, Cl_, Dc_, z);
  if (!factor(z)) return std::numeric_limits<double>::infinity();
  // Y ← (zI − A)⁻¹ Y for Y in the original coordinates: Q (zI − H)⁻¹ Qᵀ Y.
  auto solve = [&](ComplexMatrix& Y) {
    RowMajor& T = Y_;
    // Q real: its products with a complex block as two real matrix–vector products a column
    // (no packing of the n×n factor for a few columns).
    T.resize(n, Y.cols());
    for (Eigen::Index j = 0; j < Y.cols(); ++j) {
      qr_.noalias() = Q_.transpose() * Y.col(j).real();
      qi_.noalias() = Q_.transpose() * Y.col(j).imag();
      T.col(j).real() = qr_;
      T.col(j).imag() = qi_;
    }
    solve_factored(T);
    for (Eigen::Index j = 0; j < Y.cols(); ++j) {
      qr_.noalias() = Q_ * T.col(j).real();
      qi_.noalias() = Q_ * T.col(j).imag();
      Y.col(j).real() = qr_;
      Y.col(j).imag() = qi_;
    }
  };
  // X = Xr + jXi and the residual R = B − (zI − A)X = B − zX + AX in long double (real and
  // imaginary parts apart: A, B real), the solves in double; buffers kept between calls.
  Xd_ = B_.cast<Complex>();
  solve(Xd_);
  Xr_ = Xd_.real().cast<long double>();
  Xi_ = Xd_.imag().cast<long double>();
  const long double zr = z.real(), zi = z.imag();
  // Max norms by |re| + |im| in double (within √2 of the modulus).
  auto size = [](const ComplexMatrix& M) {
    return (M.real().cwiseAbs() + M.imag().cwiseAbs()).maxCoeff();
  };
  const double xn = size(Xd_);
  // Refinement contracts by about cond·(the solver's relative backward error) a step. Through
  // the Hessenberg form that error is ε‖A‖ in norm, which a graded A (entries over many orders,
  // as the closed loop of a controller next to the H∞ optimum: ‖A‖ = 3.5e9) can make far worse
  // than an LU's: the steps go on while the corrections contract fast enough to show
  // convergence within kMaxRefinementSteps (kRefinedLevel, kRefinedAccuracy); otherwise the
  // value comes from the dense LU refinement instead.
  double previous = 0.0;  // ‖correction‖ / ‖X‖ (max norms) of the step before
  bool converged = false;
  for (int step = 0; step < kMaxRefinementSteps; ++step) {
    Rr_ = Bl_ - zr * Xr_ + zi * Xi_;
    Ri_ = -zr * Xi_ - zi * Xr_;
    for (Eigen::Index j = 0; j < Xr_.cols(); ++j) {
      Rr_.col(j).noalias() += Al_ * Xr_.col(j);
      Ri_.col(j).noalias() += Al_ * Xi_.col(j);
    }
    Rd_.resize(n, Xr_.cols());
    Rd_.real() = Rr_.cast<double>();
    Rd_.imag() = Ri_.cast<double>();
    solve(Rd_);
    Xr_ += Rd_.real().cast<long double>();
    Xi_ += Rd_.imag().cast<long double>();
    const double correction = xn > 0.0 ? size(Rd_) / xn : 0.0;
    if (step > 0) {
      if (correction <= kRefinedLevel) {
        converged = true;
        break;
      }
      const double ratio = correction / previous;
      // The error left, estimated as the next correction of a linearly converging iteration.
      if (ratio < 1.0 && correction * ratio <= kRefinedAccuracy) {
        converged = true;
        break;
      }
      if (!(ratio < kMaxContraction)) break;
      // Steps still needed at this ratio: more than are left, and the dense refinement is
      // cheaper than the steps it would waste.
      const double needed = std::log(kRefinedAccuracy / correction) / std::log(ratio);
      if (step + needed > kMaxRefinementSteps) break;
    }
    previous = correction;
  }
  if (!converged) {
    hessenberg_refinement_failed_ = true;
    return dense_refined(A_, Al_, Bl_, Cl_, Dc_, z);
  }
  G_.real() = (Cl_ * Xr_).cast<double>();
  G_.imag() = (Cl_ * Xi_).cast<double>();
  G_ += Dc_;
  if (!G_.allFinite()) return std::numeric_limits<double>::infinity();
  return detail::sigma_max(G_);
}

bool FrequencyEvaluator::factor(Complex z) {
  const auto n = H_.rows();
  M_ = (-H_).cast<Complex>();
  M_.diagonal().array() += z;
  for (Eigen::Index k = 0; k + 1 < n; ++k) {
    const auto sk = static_cast<std::size_t>(k);
    swapped_[sk] = std::norm(M_(k + 1, k)) > std::norm(M_(k, k));
    if (swapped_[sk]) M_.row(k).tail(n - k).swap(M_.row(k + 1).tail(n - k));
    mult_(k) = M_(k + 1, k) == Complex(0.0) ? Complex(0.0) : divide(M_(k + 1, k), M_(k, k));
    if (mult_(k) != Complex(0.0))
      M_.row(k + 1).tail(n - k - 1) -= mult_(k) * M_.row(k).tail(n - k - 1);
  }
  for (Eigen::Index k = 0; k < n; ++k)
    if (M_(k, k) == Complex(0.0)) return false;
  return true;
}

void FrequencyEvaluator::solve_factored(RowMajor& T) const {
  const auto n = H_.rows();
  for (Eigen::Index k = 0; k + 1 < n; ++k) {
    if (swapped_[static_cast<std::size_t>(k)]) T.row(k).swap(T.row(k + 1));
    if (mult_(k) != Complex(0.0)) T.row(k + 1) -= mult_(k) * T.row(k);
  }
  for (Eigen::Index k = n - 1; k >= 0; --k) {
    if (k + 1 < n) T.row(k).noalias() -= M_.row(k).tail(n - k - 1) * T.bottomRows(n - k - 1);
    T.row(k) *= divide(Complex(1.0), M_(k, k));
  }
}

bool FrequencyEvaluator::use_schur_form(ComplexVector& poles) {
  const auto n = H_.rows();
  T_ = H_;
  Bs_ = Bq_;
  Cs_ = Cq_;
  wr_.resize(n);
  wi_.resize(n);
  if (!mateq::francis_qr(static_cast<int>(n), T_.data(), wr_.data(), wi_.data(), true, &Bs_, &Cs_))
    return false;
  poles.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) poles(i) = Complex(wr_(i), wi_(i));
  schur_ = true;
  return true;
}

bool FrequencyEvaluator::schur_solve(Complex z) {
  const auto n = T_.rows(), m = Bs_.cols();
  Sr_ = Bs_;
  Si_.setZero(n, m);
  // Row i of (zI − T)X = R: (z − T(i, i)) x_i − Σ_{j>i} T(i, j) x_j = r_i; from the bottom, each
  // solved block's columns added into the rows above (column-oriented, contiguous in T).
  Eigen::Index k = n - 1;
  while (k >= 0) {
    if (k > 0 && T_(k, k - 1) != 0.0) {
      // A 2×2 block on rows k−1, k: Cramer's rule on [z − a, −b; −c, z − d].
      const double a = T_(k - 1, k - 1), b = T_(k - 1, k), c = T_(k, k - 1), d = T_(k, k);
      const Complex za = z - a, zd = z - d, det = za * zd - b * c;
      if (det == Complex(0.0)) return false;
      const Complex inv = divide(Complex(1.0), det);
      for (Eigen::Index j = 0; j < m; ++j) {
        const Complex r1(Sr_(k - 1, j), Si_(k - 1, j)), r2(Sr_(k, j), Si_(k, j));
        const Complex x1 = (zd * r1 + b * r2) * inv, x2 = (c * r1 + za * r2) * inv;
        Sr_(k - 1, j) = x1.real(), Si_(k - 1, j) = x1.imag();
        Sr_(k, j) = x2.real(), Si_(k, j) = x2.imag();
        const auto head = k - 1;
        Sr_.col(j).head(head) +=
            T_.col(k - 1).head(head) * x1.real() + T_.col(k).head(head) * x2.real();
        Si_.col(j).head(head) +=
            T_.col(k - 1).head(head) * x1.imag() + T_.col(k).head(head) * x2.imag();
      }
      k -= 2;
      continue;
    }
    const Complex pivot = z - T_(k, k);
    if (pivot == Complex(0.0)) return false;
    const Complex inv = divide(Complex(1.0), pivot);
    for (Eigen::Index j = 0; j < m; ++j) {
      const Complex x = Complex(Sr_(k, j), Si_(k, j)) * inv;
      Sr_(k, j) = x.real(), Si_(k, j) = x.imag();
      Sr_.col(j).head(k) += T_.col(k).head(k) * x.real();
      Si_.col(j).head(k) += T_.col(k).head(k) * x.imag();
    }
    k -= 1;
  }
  return true;
}

double FrequencyEvaluator::sigma_max(double w) {
  if (refined_) return sigma_max_refined(w);
  const auto n = H_.rows();
  if ((!discrete_ && std::isinf(w)) || n == 0) return detail::sigma_max(Dc_);
  const Complex z = discrete_ ? std::polar(1.0, w) : Complex(0.0, w);
  if (schur_) {
    if (!schur_solve(z)) return std::numeric_limits<double>::infinity();
    Gr_ = Dr_;
    Gr_.noalias() += Cs_ * Sr_;
    Gi_.noalias() = Cs_ * Si_;
    G_.real() = Gr_;
    G_.imag() = Gi_;
    if (!G_.allFinite()) return std::numeric_limits<double>::infinity();
    return detail::sigma_max(G_);
  }
  if (!factor(z)) return std::numeric_limits<double>::infinity();
  X_ = Bqc_;
  solve_factored(X_);
  G_.noalias() = Cqc_ * X_;
  G_ += Dc_;
  return detail::sigma_max(G_);
}

}  // namespace maglev::norms::detail
