// Ordered real and generalised Schur forms: invariants (orthogonality, reconstruction, the
// selected eigenvalues leading) checked independently against Eigen's eigenvalue solvers.
#include "mateq/schur.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "core/errors.h"
#include "test_support/random_matrix.h"

namespace maglev::mateq {
namespace {

using test_support::random_normal_matrix;

// Backward-stable QR/QZ reconstruct their input to a modest multiple of n·ε·‖A‖.
constexpr double kReconstructionTol = 1e-12;

int count_stable(const Eigen::VectorXcd& ev, TimeDomain domain) {
  return static_cast<int>(std::count_if(
      ev.begin(), ev.end(), [&](const Complex& l) { return is_stable_eigenvalue(l, domain); }));
}

// Every invariant of an ordered real Schur form in Schur canonical form (what dtrsen and the
// Riccati routes take): orthogonal U, U T Uᵀ = A, T quasi-triangular with each 2×2 block a complex
// pair of equal diagonal entries and off-diagonal entries of opposite sign (a real pair split), the
// stable eigenvalues (as many as Eigen's EigenSolver finds) leading.
void expect_canonical_ordered(const Matrix& A) {
  const OrderedSchur s = ordered_schur(A, TimeDomain::kContinuous);
  ASSERT_EQ(s.status, Status::kSolved) << s.message;
  const Eigen::Index n = A.rows();
  EXPECT_LT((s.U.transpose() * s.U - Matrix::Identity(n, n)).norm(), kReconstructionTol);
  EXPECT_LT((s.U * s.T * s.U.transpose() - A).norm(), kReconstructionTol * A.norm());
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = j + 2; i < n; ++i) EXPECT_EQ(s.T(i, j), 0.0);
  for (Eigen::Index k = 0; k + 1 < n; ++k) {
    if (s.T(k + 1, k) == 0.0) continue;
    EXPECT_EQ(s.T(k, k), s.T(k + 1, k + 1)) << "block " << k;
    EXPECT_LT(s.T(k, k + 1) * s.T(k + 1, k), 0.0) << "block " << k;
    EXPECT_TRUE(k + 2 >= n || s.T(k + 2, k + 1) == 0.0) << "blocks overlap at " << k;
    ++k;
  }
  const Eigen::VectorXcd ev = Eigen::EigenSolver<Matrix>(A).eigenvalues();
  EXPECT_EQ(s.selected, count_stable(ev, TimeDomain::kContinuous));
  for (Eigen::Index j = 0; j < n; ++j)
    EXPECT_EQ(s.eigenvalues[j].real() < 0.0, j < s.selected) << "eigenvalue " << j;
}

TEST(OrderedSchur, ContinuousStableEigenvaluesLead) {
  expect_canonical_ordered(random_normal_matrix(9, 9, 1));
}

// A Hamiltonian [A, −G; −Q, −Aᵀ] with G, Q ⪰ 0 of random data: eigenvalues in ±λ pairs, half of
// them stable (what the Riccati routes and the H∞ γ test reduce).
Matrix random_hamiltonian(Eigen::Index n, unsigned seed) {
  const Matrix A = random_normal_matrix(n, n, seed);
  const Matrix G = random_normal_matrix(n, n, seed + 1);
  const Matrix Q = random_normal_matrix(n, n, seed + 2);
  Matrix H(2 * n, 2 * n);
  H << A, -G * G.transpose(), -Q * Q.transpose(), -A.transpose();
  return H;
}

TEST(OrderedSchur, CanonicalFormBelowAndAboveTheOwnRoutesOrder) {
  // [0 1; 1 0]: already a 2×2 block to the QR iteration, with real eigenvalues ±1 that the
  // standardisation splits so that −1 alone is selected.
  Matrix swap(2, 2);
  swap << 0.0, 1.0, 1.0, 0.0;
  expect_canonical_ordered(swap);
  expect_canonical_ordered(random_normal_matrix(9, 9, 3));
  expect_canonical_ordered(random_hamiltonian(4, 4));
  expect_canonical_ordered(random_hamiltonian(30, 7));
  // Order 202: LAPACK's dgees (from kFrancisMaxOrder).
  expect_canonical_ordered(random_hamiltonian(101, 10));
}

TEST(OrderedSchur, CustomSelectorOutsideUnitCircle) {
  const Matrix A = 0.5 * random_normal_matrix(8, 8, 2);
  const OrderedSchur s = ordered_schur(A, [](Complex l) { return std::abs(l) > 1.0; });
  ASSERT_EQ(s.status, Status::kSolved);
  const Eigen::VectorXcd ev = Eigen::EigenSolver<Matrix>(A).eigenvalues();
  const int outside = static_cast<int>(
      std::count_if(ev.begin(), ev.end(), [](const Complex& l) { return std::abs(l) > 1.0; }));
  EXPECT_EQ(s.selected, outside);
  for (Eigen::Index j = 0; j < s.selected; ++j) EXPECT_GT(std::abs(s.eigenvalues[j]), 1.0);
  // The leading columns of U span an invariant subspace: A·U1 = U1·T11.
  const Eigen::Index k = s.selected;
  EXPECT_LT((A * s.U.leftCols(k) - s.U.leftCols(k) * s.T.topLeftCorner(k, k)).norm(),
            kReconstructionTol * A.norm());
}

TEST(OrderedSchur, EmptyAndInvalid) {
  EXPECT_EQ(ordered_schur(Matrix(0, 0), TimeDomain::kContinuous).status, Status::kSolved);
  EXPECT_THROW(ordered_schur(Matrix(2, 3), TimeDomain::kContinuous), InvalidInput);
  Matrix bad = Matrix::Identity(2, 2);
  bad(1, 0) = std::nan("");
  EXPECT_THROW(ordered_schur(bad, TimeDomain::kContinuous), InvalidInput);
}

TEST(OrderedQz, DiscreteStableEigenvaluesLeadWithInfiniteOnes) {
  const Matrix A = random_normal_matrix(7, 7, 3);
  Matrix E = random_normal_matrix(7, 7, 4);
  E.col(2).setZero();  // singular E: at least one infinite eigenvalue
  const OrderedQZ s = ordered_qz(A, E, TimeDomain::kDiscrete);
  ASSERT_EQ(s.status, Status::kSolved) << s.message;
  const Eigen::Index n = A.rows();
  EXPECT_LT((s.Q * s.S * s.Z.transpose() - A).norm(), kReconstructionTol * A.norm());
  EXPECT_LT((s.Q * s.T * s.Z.transpose() - E).norm(), kReconstructionTol * E.norm());
  EXPECT_LT((s.Z.transpose() * s.Z - Matrix::Identity(n, n)).norm(), kReconstructionTol);
  int infinite = 0;
  for (Eigen::Index j = 0; j < n; ++j) {
    const bool stable = std::isfinite(s.eigenvalues[j].real()) && std::abs(s.eigenvalues[j]) < 1;
    EXPECT_EQ(stable, j < s.selected) << "eigenvalue " << j;
    infinite += std::isfinite(s.eigenvalues[j].real()) ? 0 : 1;
  }
  EXPECT_GE(infinite, 1);
  // Finite eigenvalues agree with det(A − λE) = 0 checked by Eigen's generalised solver.
  Eigen::GeneralizedEigenSolver<Matrix> ges(A, E);
  int stable_eigen = 0;
  for (Eigen::Index j = 0; j < n; ++j) {
    const Complex a(ges.alphas()[j]);
    const double b = ges.betas()[j];
    if (std::abs(b) > 1e-12 * std::abs(a) && std::abs(a / b) < 1.0) ++stable_eigen;
  }
  EXPECT_EQ(s.selected, stable_eigen);
}

}  // namespace
}  // namespace maglev::mateq
