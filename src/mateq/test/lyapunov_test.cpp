// Lyapunov and Stein equations: closed-form answers, residual invariants on random and badly
// scaled matrices, the transposed Schur-form solvers against an independent Kronecker solve, and
// the singular cases.
#include "mateq/lyapunov.h"

#include <gtest/gtest.h>

#include <random>

#include "core/errors.h"
#include "mateq/detail/schur_equations.h"
#include "mateq/schur.h"
#include "test_support/random_matrix.h"

namespace maglev::mateq {
namespace {

using test_support::random_normal_matrix;

// Bartels–Stewart is backward stable: residual relative to the data's size a modest multiple of
// n·ε (n ≤ 30 here).
constexpr double kResidualTol = 1e-13;
// Agreement with an independent Kronecker solve of a well-conditioned 6×6 equation.
constexpr double kAgreeTol = 1e-11;

// A with spectrum shifted to abscissa −0.5 (continuous) or radius 0.9 (discrete).
Matrix stable_matrix(int n, unsigned seed, bool discrete) {
  Matrix A = random_normal_matrix(n, n, seed);
  const Eigen::VectorXcd ev = Eigen::EigenSolver<Matrix>(A).eigenvalues();
  if (discrete) return 0.9 * A / ev.cwiseAbs().maxCoeff();
  return A - (ev.real().maxCoeff() + 0.5) * Matrix::Identity(n, n);
}

Matrix kron(const Matrix& a, const Matrix& b) {
  Matrix k(a.rows() * b.rows(), a.cols() * b.cols());
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    for (Eigen::Index j = 0; j < a.cols(); ++j)
      k.block(i * b.rows(), j * b.cols(), b.rows(), b.cols()) = a(i, j) * b;
  return k;
}

Vector vec(const Matrix& m) { return Eigen::Map<const Vector>(m.data(), m.size()); }

TEST(ContinuousLyapunov, DiagonalClosedForm) {
  // A = diag(−1, −2), Q = I: X_ii = 1/(2|a_i|) → diag(1/2, 1/4).
  const Matrix A = Eigen::Vector2d(-1, -2).asDiagonal();
  const LyapunovResult r = solve_continuous_lyapunov(A, Matrix::Identity(2, 2));
  ASSERT_EQ(r.status, Status::kSolved) << r.message;
  EXPECT_NEAR(r.X(0, 0), 0.5, 1e-15);
  EXPECT_NEAR(r.X(1, 1), 0.25, 1e-15);
  EXPECT_NEAR(r.X(0, 1), 0.0, 1e-15);
}

TEST(ContinuousLyapunov, RandomStableResidualAndGramianPositive) {
  const Matrix A = stable_matrix(30, 7, false);
  const Matrix B = random_normal_matrix(30, 3, 8);
  const Matrix Q = B * B.transpose();
  const LyapunovResult r = solve_continuous_lyapunov(A, Q);
  ASSERT_EQ(r.status, Status::kSolved) << r.message;
  EXPECT_LT(r.relative_residual, kResidualTol);
  // Independent residual, and the controllability Gramian of a stable A is ⪰ 0.
  EXPECT_LT((A * r.X + r.X * A.transpose() + Q).norm(),
            kResidualTol * (2 * A.norm() * r.X.norm() + Q.norm()));
  EXPECT_GT(
      Eigen::SelfAdjointEigenSolver<Matrix>(0.5 * (r.X + r.X.transpose())).eigenvalues().minCoeff(),
      -1e-12 * r.X.norm());
}

TEST(ContinuousLyapunov, BadlyScaled) {
  // Entries spanning 1e-6 … 1e6 (a diagonal similarity of a well-conditioned A): the residual
  // relative to the data stays at rounding level.
  Matrix A = stable_matrix(10, 11, false);
  Vector d(10);
  for (int i = 0; i < 10; ++i) d[i] = std::pow(10.0, -6.0 + 12.0 * i / 9.0);
  A = d.asDiagonal() * A * d.cwiseInverse().asDiagonal();
  const Matrix Q = Matrix::Identity(10, 10);
  const LyapunovResult r = solve_continuous_lyapunov(A, Q);
  ASSERT_TRUE(has_solution(r.status)) << r.message;
  EXPECT_LT(r.relative_residual, 1e-12);  // looser: the residual norm sees the 1e12 spread
}

TEST(DiscreteLyapunov, ScalarClosedForm) {
  // a·x·a − x + q = 0 → x = q / (1 − a²) = 1 / 0.75.
  const LyapunovResult r =
      solve_discrete_lyapunov(Matrix::Constant(1, 1, 0.5), Matrix::Constant(1, 1, 1.0));
  ASSERT_EQ(r.status, Status::kSolved);
  EXPECT_NEAR(r.X(0, 0), 1 / 0.75, 1e-15);
}

TEST(DiscreteLyapunov, RandomStableMatchesKronecker) {
  const Matrix A = stable_matrix(6, 3, true);
  const Matrix Q = random_normal_matrix(6, 6, 4);  // not symmetric: the solver is a Stein solver
  const LyapunovResult r = solve_discrete_lyapunov(A, Q);
  ASSERT_EQ(r.status, Status::kSolved) << r.message;
  // vec(AXAᵀ) = (A ⊗ A)·vec(X): (A ⊗ A − I)·vec(X) = −vec(Q).
  const Matrix K = kron(A, A) - Matrix::Identity(36, 36);
  const Vector x = K.fullPivLu().solve(-vec(Q));
  EXPECT_LT((vec(r.X) - x).norm(), kAgreeTol * x.norm());
  EXPECT_LT(r.relative_residual, kResidualTol);
}

TEST(DiscreteLyapunov, LargerRandomResidual) {
  const Matrix A = stable_matrix(30, 5, true);
  const LyapunovResult r = solve_discrete_lyapunov(A, Matrix::Identity(30, 30));
  ASSERT_EQ(r.status, Status::kSolved) << r.message;
  EXPECT_LT(r.relative_residual, kResidualTol);
}

TEST(SchurFormSolvers, TransposedVariantsMatchKronecker) {
  const Matrix A = random_normal_matrix(6, 6, 21);
  const OrderedSchur s = ordered_schur(A, [](Complex) { return false; });
  ASSERT_EQ(s.status, Status::kSolved);
  const Matrix& T = s.T;
  const Matrix C = random_normal_matrix(6, 6, 22);
  const Matrix I = Matrix::Identity(6, 6), I36 = Matrix::Identity(36, 36);
  // vec(MYN) = (Nᵀ ⊗ M)·vec(Y).
  struct Case {
    bool discrete, transpose;
    Matrix K;
  };
  const Case cases[] = {
      {false, false, kron(I, T) + kron(T, I)},
      {false, true, kron(I, T.transpose()) + kron(T.transpose(), I)},
      {true, false, kron(T, T) - I36},
      {true, true, kron(T.transpose(), T.transpose()) - I36},
  };
  for (const Case& c : cases) {
    Matrix Y = C;
    const bool ok = c.discrete ? detail::solve_schur_discrete(T, Y, c.transpose)
                               : detail::solve_schur_continuous(T, Y, c.transpose);
    ASSERT_TRUE(ok);
    const Vector y = c.K.fullPivLu().solve(vec(C));
    EXPECT_LT((vec(Y) - y).norm(), kAgreeTol * y.norm())
        << "discrete " << c.discrete << " transpose " << c.transpose;
  }
}

TEST(Lyapunov, SingularEquationsAreNamed) {
  const Matrix Ac = Eigen::Vector2d(1, -1).asDiagonal();  // λ1 + λ2 = 0
  const LyapunovResult rc = solve_continuous_lyapunov(Ac, Matrix::Identity(2, 2));
  EXPECT_EQ(rc.status, Status::kAssumptionViolated);
  EXPECT_NE(rc.message.find("summing to 0"), std::string::npos) << rc.message;
  const Matrix Ad = Eigen::Vector2d(2, 0.5).asDiagonal();  // λ1·λ2 = 1
  const LyapunovResult rd = solve_discrete_lyapunov(Ad, Matrix::Identity(2, 2));
  EXPECT_EQ(rd.status, Status::kAssumptionViolated);
  EXPECT_NE(rd.message.find("product 1"), std::string::npos) << rd.message;
}

TEST(Lyapunov, InvalidShapes) {
  EXPECT_THROW(solve_continuous_lyapunov(Matrix::Identity(2, 3), Matrix::Identity(2, 2)),
               InvalidInput);
  EXPECT_THROW(solve_discrete_lyapunov(-Matrix::Identity(2, 2), Matrix::Identity(3, 3)),
               InvalidInput);
}

}  // namespace
}  // namespace maglev::mateq
