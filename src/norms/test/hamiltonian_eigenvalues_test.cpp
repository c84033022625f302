// Van Loan's square-reduced Hamiltonian eigenvalues against a general eigensolver on H.
#include "norms/detail/hamiltonian_eigenvalues.h"
#include "test_support/random_matrix.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace maglev::norms::detail {
namespace {

using test_support::random_uniform_matrix;

// Van Loan's method loses up to half the digits of eigenvalues much smaller than ‖H‖
// (error O(ε‖H‖²/|μ|)); the test matrices have ‖H‖ ~ 10 and |μ| ≳ 0.1, so 1e-9 relative to ‖H‖²
// is far above the rounding level and far below any eigenvalue gap.
constexpr double kSquaredTol = 1e-9;

// Greedy nearest matching of two multisets; the largest distance of a matched pair.
double max_matching_distance(const std::vector<Complex>& a, std::vector<Complex> b) {
  double worst = 0.0;
  for (const Complex& x : a) {
    auto it = std::min_element(b.begin(), b.end(), [&](Complex u, Complex v) {
      return std::abs(u - x) < std::abs(v - x);
    });
    worst = std::max(worst, std::abs(*it - x));
    b.erase(it);
  }
  return worst;
}

TEST(SquaredHamiltonianEigenvalues, MatchSquaresOfGeneralEigenvalues) {
  std::mt19937_64 g(7);
  for (Eigen::Index n : {1, 2, 3, 5, 12, 25, 60}) {
    const Matrix F = random_uniform_matrix(n, n, g);
    const Matrix Bm = random_uniform_matrix(n, 2, g), Cm = random_uniform_matrix(2, n, g);
    const Matrix G = Bm * Bm.transpose(), Q = -Cm.transpose() * Cm;
    Matrix H(2 * n, 2 * n);
    H << F, G, Q, -F.transpose();
    const Eigen::VectorXcd mu = Eigen::EigenSolver<Matrix>(H, false).eigenvalues();
    // Each ν is the square of a pair ±μ: every μ² appears twice among the 2n values.
    std::vector<Complex> ref;
    for (Eigen::Index i = 0; i < 2 * n; ++i) ref.push_back(mu(i) * mu(i));
    SquaredHamiltonianEigenvalues sq(n);
    ASSERT_TRUE(sq.compute(F, G, Q));
    std::vector<Complex> got;
    for (Eigen::Index i = 0; i < n; ++i) {
      got.push_back(sq.nu(i));
      got.push_back(sq.nu(i));
    }
    const double scale = H.cwiseAbs().colwise().sum().maxCoeff();
    EXPECT_LE(max_matching_distance(ref, got), kSquaredTol * scale * scale) << "n = " << n;
  }
}

}  // namespace
}  // namespace maglev::norms::detail
