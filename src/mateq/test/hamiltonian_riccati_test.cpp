// X = U21·U11⁻¹ from Hamiltonians and pencils whose stabilising solutions are known in closed
// form, and the named outcomes when none exists.
#include "mateq/hamiltonian_riccati.h"

#include <gtest/gtest.h>

#include <cmath>

namespace maglev::mateq {
namespace {

// The examples are 2×2 with entries O(1): the Schur route loses a few ε to rounding.
constexpr double kExactTol = 1e-13;

TEST(RiccatiFromHamiltonian, SlicotSb02mdExample) {
  // SLICOT SB02MD example (doc/SB02MD.html): A = [0 1; 0 0], G = B·Bᵀ with B = [0; 1],
  // Q = diag(1, 2); published X = [2 1; 1 2].
  Matrix H(4, 4);
  H << 0, 1, 0, 0,  //
      0, 0, 0, -1,  //
      -1, 0, 0, 0,  //
      0, -2, -1, 0;
  const SubspaceSolution r = riccati_from_hamiltonian(H);
  ASSERT_EQ(r.status, Status::kSolved) << r.message;
  Matrix X0(2, 2);
  X0 << 2, 1, 1, 2;
  EXPECT_LT((r.X - X0).norm(), kExactTol * X0.norm());
  EXPECT_EQ(r.eigenvalues.size(), 4);
  // Closed loop A − G·X = [0 1; −1 −2]: double pole at −1.
  EXPECT_NEAR(r.eigenvalues[0].real(), -1.0, 1e-7);  // defective: perturbed by √ε
  EXPECT_NEAR(r.eigenvalues[1].real(), -1.0, 1e-7);
  EXPECT_GT(r.stability_margin, 0.1);
  EXPECT_LT(r.cond_u11, 10.0);
}

TEST(RiccatiFromHamiltonian, ImaginaryAxisEigenvaluesAreNamed) {
  // A = rotation [0 1; −1 0], G = 0, Q = 0: eigenvalues ±i (twice), no stabilising solution.
  Matrix H = Matrix::Zero(4, 4);
  H(0, 1) = 1;
  H(1, 0) = -1;
  H(2, 3) = 1;
  H(3, 2) = -1;
  const SubspaceSolution r = riccati_from_hamiltonian(H);
  EXPECT_EQ(r.status, Status::kNoStabilizingSolution);
  EXPECT_NE(r.message.find("imaginary axis"), std::string::npos) << r.message;
  EXPECT_LT(r.stability_margin, kDefaultAxisTolerance);
}

TEST(RiccatiFromHamiltonian, UnreachableUnstableModeIsNamed) {
  // A = 1, B = 0, Q = 1: H = [1 0; −1 −1]; the stable eigenvector is [0; 1], so U11 = 0.
  Matrix H(2, 2);
  H << 1, 0, -1, -1;
  const SubspaceSolution r = riccati_from_hamiltonian(H);
  EXPECT_EQ(r.status, Status::kNoStabilizingSolution);
  EXPECT_NE(r.message.find("U11"), std::string::npos) << r.message;
}

TEST(RiccatiFromHamiltonian, IndefiniteGAsInHinf) {
  // Scalar H∞-type equation 2aX − gX² + q = 0 with g < 0 (indefinite in the matrix case):
  // a = −1, g = −0.5, q = 1; roots X = (2a ± √(4a² + 4gq)) / (2g); the stabilising one makes
  // a − gX < 0.
  const double a = -1, g = -0.5, q = 1;
  Matrix H(2, 2);
  H << a, -g, -q, -a;
  const SubspaceSolution r = riccati_from_hamiltonian(H);
  ASSERT_EQ(r.status, Status::kSolved) << r.message;
  const double x1 = (2 * a + std::sqrt(4 * a * a + 4 * g * q)) / (2 * g);
  const double x2 = (2 * a - std::sqrt(4 * a * a + 4 * g * q)) / (2 * g);
  const double x = (a - g * x1 < 0) ? x1 : x2;
  EXPECT_NEAR(r.X(0, 0), x, kExactTol * std::abs(x));
  EXPECT_LT(a - g * r.X(0, 0), 0.0);
}

TEST(RiccatiFromPencil, DiscreteScalarSymplecticPencil) {
  // DARE with A = 2, B = 1, R = 1, Q = 1: −X² + 4X + 1 = 0, stabilising X = 2 + √5.
  // Symplectic pencil L − λM, L = [A 0; −Q 1], M = [1 G; 0 Aᵀ], G = B·R⁻¹·Bᵀ.
  Matrix L(2, 2), M(2, 2);
  L << 2, 0, -1, 1;
  M << 1, 1, 0, 2;
  const SubspaceSolution r = riccati_from_pencil(L, M, TimeDomain::kDiscrete);
  ASSERT_EQ(r.status, Status::kSolved) << r.message;
  EXPECT_NEAR(r.X(0, 0), 2 + std::sqrt(5.0), kExactTol * 5);
  // Closed-loop pole A − B(R + X)⁻¹X·A = 2/(1 + X), inside the unit circle.
  EXPECT_NEAR(std::abs(r.eigenvalues[0]), 2 / (3 + std::sqrt(5.0)), kExactTol);
}

TEST(RiccatiFromPencil, UnitCircleEigenvalueIsNamed) {
  // A = 1 with B = 0 (G = 0) and Q = 0: eigenvalues 1 and 1 on the unit circle.
  Matrix L(2, 2), M(2, 2);
  L << 1, 0, 0, 1;
  M << 1, 0, 0, 1;
  const SubspaceSolution r = riccati_from_pencil(L, M, TimeDomain::kDiscrete);
  EXPECT_EQ(r.status, Status::kNoStabilizingSolution);
  EXPECT_NE(r.message.find("unit circle"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace maglev::mateq
