// The level test: crossings of a first-order lag at a known level, none above its peak, and the
// refusal of a level at or below σ̄(D).
#include "norms/level_set.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

namespace maglev::norms {
namespace {

// σ̄ of G(s) = 1/(s + 1) is 1/√(1 + ω²): the level 1/2 is crossed at ω = √3 only. The crossing
// comes from ν = −ω² with an error of a few ε‖H‖², ‖H‖ ≈ 2 here.
constexpr double kCrossingTol = 1e-12;

std::vector<double> crossings(HamiltonianLevelSet& ls) {
  std::vector<double> w;
  for (Eigen::Index i = 0; i < ls.order(); ++i)
    if (ls.nu_on_axis(ls.nu(i))) w.push_back(std::sqrt(std::max(0.0, -ls.nu(i).real())));
  return w;
}

TEST(HamiltonianLevelSet, FirstOrderLagCrossesHalfAtRootThree) {
  const Matrix A = Matrix::Constant(1, 1, -1.0), B = Matrix::Ones(1, 1), C = Matrix::Ones(1, 1);
  const Matrix D = Matrix::Zero(1, 1);
  HamiltonianLevelSet ls;
  ls.reset(A, B, C, D);
  ASSERT_TRUE(ls.build(0.5));
  ASSERT_TRUE(ls.compute_squared_eigenvalues());
  const std::vector<double> w = crossings(ls);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NEAR(w[0], std::sqrt(3.0), kCrossingTol);
  // The full eigenproblem of H finds the same crossing, ±j√3.
  double tol = 0.0;
  const std::optional<ComplexVector> mu = ls.hamiltonian_eigenvalues(tol);
  ASSERT_TRUE(mu.has_value());
  ASSERT_EQ(mu->size(), 2);
  for (Eigen::Index i = 0; i < 2; ++i) {
    EXPECT_TRUE(on_imaginary_axis((*mu)(i), tol));
    EXPECT_NEAR(std::abs((*mu)(i).imag()), std::sqrt(3.0), kCrossingTol);
  }
  // Above the peak σ̄(0) = 1 there is no crossing.
  ASSERT_TRUE(ls.build(1.5));
  ASSERT_TRUE(ls.compute_squared_eigenvalues());
  EXPECT_TRUE(crossings(ls).empty());
}

TEST(HamiltonianLevelSet, LevelNotAboveSigmaMaxOfDIsRefused) {
  const Matrix A = Matrix::Constant(1, 1, -1.0), B = Matrix::Ones(1, 1), C = Matrix::Ones(1, 1);
  const Matrix D = Matrix::Constant(1, 1, 2.0);
  HamiltonianLevelSet ls;
  ls.reset(A, B, C, D);
  EXPECT_FALSE(ls.build(1.0));
  EXPECT_TRUE(ls.build(3.0));
}

TEST(OnImaginaryAxis, RelativeAndAbsoluteTerms) {
  EXPECT_TRUE(on_imaginary_axis(Complex(0.0, 1.0), 0.0));
  EXPECT_TRUE(on_imaginary_axis(Complex(0.5 * kLevelAxisRelTol, 1.0), 0.0));
  EXPECT_FALSE(on_imaginary_axis(Complex(2.0 * kLevelAxisRelTol, 1.0), 0.0));
  EXPECT_TRUE(on_imaginary_axis(Complex(2.0 * kLevelAxisRelTol, 1.0), 2.0 * kLevelAxisRelTol));
}

}  // namespace
}  // namespace maglev::norms
