// Tests of the double-shift QR iteration (mateq/francis_qr.h): its eigenvalues against
// Eigen's EigenSolver (an independent real Schur implementation) and against matrices of known
// spectrum; in Schur mode the invariants of the form (quasi-triangular, a similarity: the
// transfer function C(zI − H)⁻¹B unchanged through the transformed B and C).
#include "mateq/francis_qr.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <random>
#include <vector>

#include "test_support/random_matrix.h"

namespace maglev::mateq {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

Matrix random_hessenberg(Eigen::Index n, std::mt19937_64& g) {
  const Matrix A = test_support::random_uniform_matrix(n, n, g);
  return Eigen::HessenbergDecomposition<Matrix>(A).matrixH();
}

// Eigenvalues sorted by (real, imaginary) part.
std::vector<Complex> sorted(std::vector<Complex> v) {
  std::sort(v.begin(), v.end(), [](Complex a, Complex b) {
    return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
  });
  return v;
}

std::vector<Complex> francis_eigenvalues(Matrix H, bool schur) {
  const int n = static_cast<int>(H.rows());
  std::vector<double> wr(n), wi(n);
  EXPECT_TRUE(francis_qr(n, H.data(), wr.data(), wi.data(), schur));
  std::vector<Complex> ev;
  for (int i = 0; i < n; ++i) ev.emplace_back(wr[i], wi[i]);
  return ev;
}

// Each eigenvalue of `a` has one of `b` within tol (both multisets of the same size), matched
// greedily: enough for the simple spectra of random matrices.
void expect_same_spectrum(const std::vector<Complex>& a, const std::vector<Complex>& b,
                          double tol) {
  ASSERT_EQ(a.size(), b.size());
  std::vector<bool> used(b.size(), false);
  for (const Complex x : a) {
    double best = std::numeric_limits<double>::infinity();
    std::size_t at = 0;
    for (std::size_t j = 0; j < b.size(); ++j)
      if (!used[j] && std::abs(x - b[j]) < best) best = std::abs(x - b[j]), at = j;
    EXPECT_LE(best, tol) << "eigenvalue " << x;
    used[at] = true;
  }
}

TEST(FrancisQr, RandomHessenbergMatchesEigenSolver) {
  // Backward stable: each eigenvalue moves by O(ε‖H‖·κ); the random matrices have κ ≲ 1e3, so
  // 1e4·ε·‖H‖ (order · ε · ‖H‖ · a margin) separates rounding from a wrong eigenvalue.
  std::mt19937_64 g(7);
  for (int n : {1, 2, 3, 4, 5, 8, 13, 30, 60, 74, 150, 199}) {
    for (int trial = 0; trial < 3; ++trial) {
      const Matrix H = random_hessenberg(n, g);
      const Eigen::VectorXcd ref = Eigen::EigenSolver<Matrix>(H, false).eigenvalues();
      const std::vector<Complex> want(ref.data(), ref.data() + n);
      const double tol = 1e4 * kEps * H.norm();
      expect_same_spectrum(francis_eigenvalues(H, false), want, tol);
      expect_same_spectrum(francis_eigenvalues(H, true), want, tol);
    }
  }
}

TEST(FrancisQr, KnownSpectrumWithLightDampingAndSpread) {
  // A = V Λ V⁻¹ with Λ block-diagonal: pairs −ζω ± jω√(1 − ζ²) of damping ζ = 1e-5 … 1e-1 and
  // real poles −1e-6 … −1e3, V a random well-conditioned matrix; the eigenvalues of its
  // Hessenberg form must come back to O(ε‖A‖κ(V)) (analytic spectrum), real poles real and
  // pairs conjugate.
  std::mt19937_64 g(11);
  const std::vector<std::pair<double, double>> pairs{{1.0, 1e-5}, {30.0, 1e-3}, {0.2, 0.1}};
  const std::vector<double> reals{-1e-6, -0.5, -1e3};
  const int n = static_cast<int>(2 * pairs.size() + reals.size());
  Matrix L = Matrix::Zero(n, n);
  std::vector<Complex> want;
  int k = 0;
  for (auto [w, z] : pairs) {
    const double re = -z * w, im = w * std::sqrt(1 - z * z);
    L(k, k) = L(k + 1, k + 1) = re;
    L(k, k + 1) = im;
    L(k + 1, k) = -im;
    want.emplace_back(re, im);
    want.emplace_back(re, -im);
    k += 2;
  }
  for (double r : reals) {
    L(k, k) = r;
    want.emplace_back(r, 0.0);
    ++k;
  }
  const Matrix V = Matrix::Identity(n, n) + 0.3 * test_support::random_uniform_matrix(n, n, g);
  const Matrix A = V * L * V.inverse();
  const Matrix H = Eigen::HessenbergDecomposition<Matrix>(A).matrixH();
  const double cond = V.norm() * V.inverse().norm();
  const double tol = 100.0 * kEps * A.norm() * cond;
  for (bool schur : {false, true}) {
    const std::vector<Complex> got = francis_eigenvalues(H, schur);
    expect_same_spectrum(got, want, tol);
    for (const Complex x : got)
      if (std::abs(x.imag()) < 1e-3) {
        EXPECT_EQ(x.imag(), 0.0) << "real eigenvalue " << x;
      }
  }
}

TEST(FrancisQr, SchurFormIsQuasiTriangularAndASimilarity) {
  // T = Zᵀ H Z with B ← Zᵀ B, C ← C Z: C(zI − T)⁻¹B is C(zI − H)⁻¹B (a similarity), to rounding
  // relative to the condition of zI − H (kept ≲ 1e3 by z away from the spectrum); T zero below
  // the subdiagonal and with no two consecutive nonzero subdiagonal entries.
  std::mt19937_64 g(5);
  for (int n : {2, 3, 7, 20, 45}) {
    const Matrix H = random_hessenberg(n, g);
    const Matrix B = test_support::random_uniform_matrix(n, 2, g);
    const Matrix C = test_support::random_uniform_matrix(3, n, g);
    Matrix T = H, Bs = B, Cs = C;
    std::vector<double> wr(n), wi(n);
    ASSERT_TRUE(francis_qr(n, T.data(), wr.data(), wi.data(), true, &Bs, &Cs));
    for (int j = 0; j < n; ++j)
      for (int i = j + 2; i < n; ++i) EXPECT_EQ(T(i, j), 0.0);
    for (int i = 1; i + 1 < n; ++i)
      EXPECT_FALSE(T(i, i - 1) != 0.0 && T(i + 1, i) != 0.0) << "n " << n << " row " << i;
    const Complex z(0.3, 2.0 * std::sqrt(static_cast<double>(n)) + 1.0);
    auto response = [&](const Matrix& M, const Matrix& b, const Matrix& c) {
      ComplexMatrix Z = -M.cast<Complex>();
      Z.diagonal().array() += z;
      return ComplexMatrix(c.cast<Complex>() * Z.partialPivLu().solve(b.cast<Complex>()));
    };
    const ComplexMatrix G = response(H, B, C), Gs = response(T, Bs, Cs);
    EXPECT_LE((G - Gs).norm(), 1e4 * kEps * n * G.norm()) << "n " << n;
  }
}

TEST(FrancisQr, ZeroAndTriangularMatrices) {
  // Exact answers: a zero matrix has only zero eigenvalues, a triangular one its diagonal.
  for (int n : {1, 3, 6}) {
    const std::vector<Complex> zero = francis_eigenvalues(Matrix::Zero(n, n), false);
    for (const Complex x : zero) EXPECT_EQ(x, Complex(0.0));
    Matrix U = Matrix::Zero(n, n);
    std::vector<Complex> diag;
    for (int i = 0; i < n; ++i) {
      U(i, i) = i + 1.0;
      diag.emplace_back(i + 1.0, 0.0);
      for (int j = i + 1; j < n; ++j) U(i, j) = 0.5;
    }
    EXPECT_EQ(sorted(francis_eigenvalues(U, true)), sorted(diag));
  }
}

}  // namespace
}  // namespace maglev::mateq
