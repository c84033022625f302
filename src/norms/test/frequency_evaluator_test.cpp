// Tests of the Hessenberg frequency evaluator (norms/frequency_evaluator.h): its plain and its
// refined σ̄ against a dense solve in long double, on a system whose poles span 13 decades, where
// the plain evaluation in double is visibly off.
#include "norms/detail/frequency_evaluator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <random>

namespace maglev::norms::detail {
namespace {

// A = T J T⁻¹ with J = diag(−2⁻²², −2⁻¹⁶, −1, −2²¹) and T = (I + N)(I + M) (N strictly upper,
// M strictly lower triangular, entries 0 and 1, so (I + N)⁻¹ = I − N + N² − N³ in integers, and
// the same for M): A is full, and every entry of A, of B' = T⁻¹B and
// C' = CT is a sum of few powers of two, exact in double, so the system given IS the one whose
// transfer function G(s) = Σᵢ C'(:, i) B'(i, :) / (s − λᵢ) is evaluated below (in long double,
// from the partial fractions: no cancellation, error a few ε of long double). Poles over 13
// decades (the spread of the DC motor's closed loop near its H∞ optimum, ../shared/cases:
// hinf_julia_numdiff2_dcmotor): ε·‖A‖/|λ_min| ≈ 2.2e-16·2e6/2.4e-7 ≈ 2e-3.
struct Exact {
  Matrix A, B, C, D;
  Vector poles;
  Matrix Bp, Cp;
};

Exact exact_stiff_system() {
  Exact e;
  e.poles.resize(4);
  e.poles << -std::ldexp(1.0, -22), -std::ldexp(1.0, -16), -1.0, -std::ldexp(1.0, 21);
  Matrix N = Matrix::Zero(4, 4), M = Matrix::Zero(4, 4);
  N(0, 1) = N(0, 3) = N(1, 2) = N(2, 3) = 1.0;
  M(1, 0) = M(2, 0) = M(3, 1) = M(3, 2) = 1.0;
  const Matrix I = Matrix::Identity(4, 4);
  auto inverse = [&I](const Matrix& X) { return Matrix(I - X + X * X - X * X * X); };
  const Matrix T = (I + N) * (I + M), Ti = inverse(M) * inverse(N);
  const Matrix J = e.poles.asDiagonal();
  e.A = T * J * Ti;
  e.B = Matrix(4, 2);
  e.B << 1, 0, 0, 1, 1, 1, 0, -1;
  e.C = Matrix(2, 4);
  e.C << 1, 0, 1, 0, 0, 1, 0, 1;
  e.D = Matrix::Zero(2, 2);
  e.Bp = Ti * e.B;
  e.Cp = e.C * T;
  return e;
}

double sigma_exact(const Exact& e, double w) {
  using CL = std::complex<long double>;
  Eigen::Matrix<CL, 2, 2> G = Eigen::Matrix<CL, 2, 2>::Zero();
  for (int i = 0; i < 4; ++i)
    G += (e.Cp.col(i).cast<long double>() * e.Bp.row(i).cast<long double>()).cast<CL>() /
         (CL(0.0L, static_cast<long double>(w)) - static_cast<long double>(e.poles(i)));
  return static_cast<double>(Eigen::JacobiSVD<Eigen::Matrix<CL, 2, 2>>(G).singularValues()(0));
}

TEST(FrequencyEvaluator, RefinedMatchesTheExactValueWherePlainDoubleDoesNot) {
  const Exact e = exact_stiff_system();
  FrequencyEvaluator fe(e.A, e.B, e.C, e.D, false);
  // Relative errors against the exact value. Up to 1e-5 rad/s the solve's condition is about
  // ‖A‖/|λ_min| ≈ 1e13 (times κ(T)²): plain double is off by up to ε·cond (measured 8e-3 at
  // ω = 0), the refinement's long-double residuals leave about ε_ld·cond with ε_ld = 5.4e-20
  // (measured 3.5e-6; the LU-based refinement 2.6e-6). Above, cond ≤ 1e9 and refinement is
  // exact to ~1e-13.
  constexpr double kLowBandRefined = 2e-5;
  constexpr double kHighBandRefined = 1e-10;
  for (const double w : {0.0, 1e-8, 1e-7, 1e-6, 1e-5, 1e-3, 1.0, 3.0, 1e3, 1e7}) {
    const double ref = sigma_exact(e, w);
    const double plain = std::abs(fe.sigma_max(w) - ref) / ref;
    const double refined = std::abs(fe.sigma_max_refined(w) - ref) / ref;
    // The dense refined evaluation (the same refinement on an LU of zI − A), for comparison.
    const double dense =
        std::abs(sigma_max_refined(e.A, e.B, e.C, e.D.cast<Complex>(), Complex(0.0, w)) - ref) /
        ref;
    const double bound = w <= 1e-5 ? kLowBandRefined : kHighBandRefined;
    EXPECT_LT(refined, bound) << "w = " << w << " (plain " << plain << ")";
    EXPECT_LT(dense, bound) << "w = " << w;
    // Where plain double is visibly wrong, the refinement gains at least two digits on it.
    if (plain > 1e-6) {
      EXPECT_LT(100.0 * refined, plain) << "w = " << w;
    }
  }
  // The system does exercise the refinement: plain double is wrong in the 3rd digit at ω = 0.
  EXPECT_GT(std::abs(fe.sigma_max(0.0) - sigma_exact(e, 0.0)) / sigma_exact(e, 0.0), 1e-3);
}

TEST(FrequencyEvaluator, RefinedIsInfiniteAtAPole) {
  Matrix A(2, 2);
  A << 0.0, 1.0, -4.0, 0.0;  // poles ±2j
  const Matrix B = Matrix::Identity(2, 1), C = Matrix::Identity(1, 2), D = Matrix::Zero(1, 1);
  FrequencyEvaluator fe(A, B, C, D, false);
  EXPECT_TRUE(std::isinf(fe.sigma_max_refined(2.0)));
  // Away from it, the analytic value: G(s) = 1/(s² + 4), |G(j)| = 1/3.
  EXPECT_NEAR(fe.sigma_max_refined(1.0), 1.0 / 3.0, 1e-15);
}

}  // namespace
}  // namespace maglev::norms::detail
