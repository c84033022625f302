#include "lti/analysis.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/errors.h"
#include "lti/frequency_response.h"
#include "lti/test/lti_test_support.h"

namespace maglev::lti {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
// eigenvalues of well-separated poles of small, well-conditioned matrices: backward stable QR,
// so a few hundred ε relative
constexpr double kPoleTol = 1e-12;
// transfer-function agreement after orthogonal reductions of ≤ 20 states: ~1e3·n·ε relative
constexpr double kResponseTol = 1e-9;

std::vector<double> sorted_real(const ComplexVector& v) {
  std::vector<double> r;
  for (const auto& z : v) r.push_back(z.real());
  std::sort(r.begin(), r.end());
  return r;
}

TEST(Poles, CompanionMatrixHasTheRootsOfItsPolynomial) {
  // s² + 3s + 2 = (s + 1)(s + 2): poles −1, −2 (analytic)
  Matrix A(2, 2);
  A << 0, 1, -2, -3;
  const StateSpace sys(A, Matrix::Zero(2, 1), Matrix::Zero(1, 2), Matrix::Zero(1, 1));
  const auto p = sorted_real(poles(sys));
  ASSERT_EQ(p.size(), 2u);
  EXPECT_NEAR(p[0], -2.0, kPoleTol);
  EXPECT_NEAR(p[1], -1.0, kPoleTol);
}

TEST(Poles, BadlyScaledMatrixKeepsItsEigenvalues) {
  // T⁻¹ diag(−1, −2, −3) T with T = diag(1, 1e6, 1e-6) plus a strictly upper coupling: the
  // eigenvalues are the diagonal (triangular matrix), however the scaling spreads the entries.
  Matrix A(3, 3);
  A << -1, 1e6, 1e-6, 0, -2, 1e12, 0, 0, -3;
  const StateSpace sys(A, Matrix::Zero(3, 0), Matrix::Zero(0, 3), Matrix::Zero(0, 0));
  const auto p = sorted_real(poles(sys));
  EXPECT_NEAR(p[0], -3.0, 1e-9);
  EXPECT_NEAR(p[1], -2.0, 1e-9);
  EXPECT_NEAR(p[2], -1.0, 1e-9);
}

TEST(IsStable, ContinuousDiscreteAndMargin) {
  Matrix A(1, 1);
  A << -0.5;
  const Matrix B = Matrix::Ones(1, 1), C = Matrix::Ones(1, 1), D = Matrix::Zero(1, 1);
  EXPECT_TRUE(is_stable(StateSpace(A, B, C, D)));
  EXPECT_TRUE(is_stable(StateSpace(A, B, C, D), 0.4));
  EXPECT_FALSE(is_stable(StateSpace(A, B, C, D), 0.5));
  EXPECT_FALSE(is_stable(StateSpace(-A, B, C, D)));
  // discrete: |−0.5| < 1 stable; margin 0.6 asks |z| < 0.4
  EXPECT_TRUE(is_stable(StateSpace(A, B, C, D, 0.1)));
  EXPECT_FALSE(is_stable(StateSpace(A, B, C, D, 0.1), 0.6));
  A << 1.0;  // z = 1: marginal, not asymptotically stable
  EXPECT_FALSE(is_stable(StateSpace(A, B, C, D, 0.1)));
  EXPECT_TRUE(is_stable(StateSpace::gain(Matrix::Ones(2, 2))));
  EXPECT_THROW(is_stable(StateSpace(A, B, C, D), -1.0), InvalidInput);
  EXPECT_THROW(is_stable(StateSpace(A, B, C, D, 0.1), 1.0), InvalidInput);
}

TEST(DcGain, FirstOrderLagIntegratorAndDiscrete) {
  const Matrix one = Matrix::Ones(1, 1);
  // 2/(s + 4): G(0) = 0.5
  EXPECT_NEAR(dc_gain(StateSpace(-4 * one, one, 2 * one, 0 * one))(0, 0), 0.5, 1e-15);
  // 1/s: +Inf (Octave dcgain(tf(1,[1 0])) = Inf)
  EXPECT_TRUE(std::isinf(dc_gain(StateSpace(0 * one, one, one, 0 * one))(0, 0)));
  // discrete 1/(z − 0.5) + 3: G(1) = 2 + 3
  EXPECT_NEAR(dc_gain(StateSpace(0.5 * one, one, one, 3 * one, 0.1))(0, 0), 5.0, 1e-15);
}

TEST(DcGain, UncontrollablePoleAtZeroDoesNotMakeItInfinite) {
  // A = diag(0, −1), B = [0; 1], C = [1 1]: G(s) = 1/(s + 1), the mode at 0 is uncontrollable
  Matrix A = Matrix::Zero(2, 2), B(2, 1), C(1, 2);
  A(1, 1) = -1;
  B << 0, 1;
  C << 1, 1;
  const Matrix G = dc_gain(StateSpace(A, B, C, Matrix::Zero(1, 1)));
  EXPECT_NEAR(G(0, 0), 1.0, 1e-14);
}

TEST(DcGain, MimoEntriesWithAndWithoutIntegrator) {
  // G = [1/s  0; 0  3/(s+3)] (block diagonal states): entry (0,0) infinite, (1,1) = 1
  Matrix A = Matrix::Zero(2, 2), B = Matrix::Identity(2, 2), C = Matrix::Identity(2, 2);
  A(1, 1) = -3;
  C(1, 1) = 3;
  const Matrix G = dc_gain(StateSpace(A, B, C, Matrix::Zero(2, 2)));
  EXPECT_TRUE(std::isinf(G(0, 0)));
  EXPECT_EQ(G(0, 1), 0.0);
  EXPECT_EQ(G(1, 0), 0.0);
  EXPECT_NEAR(G(1, 1), 1.0, 1e-14);
}

// A system whose structure is known: `nm` controllable and observable modes, `nu` modes not
// reached by B, `no` modes not seen by C, hidden by a random (badly scaled) change of basis.
StateSpace with_hidden_modes(int nm, int nu, int no, unsigned seed, double scale_spread) {
  const StateSpace core = test::random_stable_system(nm, 2, 2, seed);
  const StateSpace unc = test::random_stable_system(nu, 2, 2, seed + 1);
  const StateSpace uno = test::random_stable_system(no, 2, 2, seed + 2);
  const int n = nm + nu + no;
  Matrix A = Matrix::Zero(n, n), B = Matrix::Zero(n, 2), C = Matrix::Zero(2, n);
  A.block(0, 0, nm, nm) = core.A();
  A.block(nm, nm, nu, nu) = unc.A();
  A.block(nm + nu, nm + nu, no, no) = uno.A();
  B.topRows(nm) = core.B();
  B.bottomRows(no) = uno.B();  // the unobservable modes are driven but not seen
  C.leftCols(nm) = core.C();
  C.middleCols(nm, nu) = unc.C();  // the uncontrollable modes are seen but not driven
  // x = T x̃, T = Q·diag(10^(…)): orthogonal mixing, then scaling over `scale_spread` decades
  const StateSpace mix = test::random_stable_system(n, 0, 0, seed + 3);
  const Eigen::HouseholderQR<Matrix> qr(mix.A());
  Vector s(n);
  for (int i = 0; i < n; ++i)
    s(i) = std::pow(10.0, scale_spread * (static_cast<double>(i) / std::max(n - 1, 1) - 0.5));
  const Matrix T = Matrix(qr.householderQ()) * s.asDiagonal();
  const Matrix Ti = T.inverse();
  return StateSpace(Ti * A * T, Ti * B, C * T, core.D());
}

TEST(MinimalRealization, RemovesExactlyTheUncontrollableAndUnobservableModes) {
  const Vector w = log_frequency_grid(1e-2, 1e2, 30);
  for (unsigned seed : {1u, 2u, 3u}) {
    const StateSpace sys = with_hidden_modes(6, 3, 2, 10 * seed, 0.0);
    EXPECT_EQ(controllable_dimension(sys), 8) << seed;  // 6 + the 2 unobservable ones
    EXPECT_EQ(observable_dimension(sys), 9) << seed;    // 6 + the 3 uncontrollable ones
    const StateSpace min = minimal_realization(sys);
    ASSERT_EQ(min.nx(), 6) << seed;
    EXPECT_TRUE(is_controllable(min));
    EXPECT_TRUE(is_observable(min));
    EXPECT_LT(test::relative_response_difference(min, sys, w), kResponseTol) << seed;
  }
}

TEST(MinimalRealization, BadlyScaledCoordinates) {
  // the same structure behind state scalings spread over 4 decades
  const Vector w = log_frequency_grid(1e-2, 1e2, 30);
  const StateSpace sys = with_hidden_modes(5, 2, 2, 77, 4.0);
  const StateSpace min = minimal_realization(sys);
  EXPECT_EQ(min.nx(), 5);
  EXPECT_LT(test::relative_response_difference(min, sys, w), 1e3 * kResponseTol);
}

TEST(MinimalRealization, TwentyStatesAlreadyMinimalAreKept) {
  const StateSpace sys = test::random_stable_system(20, 3, 2, 5);
  const StateSpace min = minimal_realization(sys);
  EXPECT_EQ(min.nx(), 20);
  EXPECT_LT(test::relative_response_difference(min, sys, log_frequency_grid(1e-2, 1e2, 20)),
            kResponseTol);
}

TEST(Balance, ScalingIsExactSimilarity) {
  Matrix A(2, 2), B(2, 1), C(1, 2);
  A << -1, 1e8, 1e-8, -2;
  B << 1e4, 1e-4;
  C << 1e-4, 1e4;
  const StateSpace sys(A, B, C, Matrix::Zero(1, 1));
  const BalancedSystem b = balance(sys);
  for (Eigen::Index i = 0; i < 2; ++i)  // powers of two only: exact
    EXPECT_EQ(std::exp2(std::round(std::log2(b.scaling(i)))), b.scaling(i));
  EXPECT_LT(b.sys.A().cwiseAbs().maxCoeff(), 1e-3 * A.cwiseAbs().maxCoeff());
  EXPECT_LT(test::relative_response_difference(b.sys, sys, log_frequency_grid(1e-2, 1e2, 20)),
            100 * kEps);
}

}  // namespace
}  // namespace maglev::lti
