#include "lti/discretize.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "core/errors.h"
#include "lti/frequency_response.h"
#include "lti/test/lti_test_support.h"

namespace maglev::lti {
namespace {

// closed forms evaluated in double: a few ε
constexpr double kAnalyticTol = 1e-14;
// discrete response against the continuous one mapped by an exact identity (tustin: z ↔ s):
// only rounding in the solves of ≤ 20 states
constexpr double kIdentityTol = 1e-10;

TEST(C2dZoh, FirstOrderLagClosedForm) {
  // G = 1/(s + a): A_d = e^{−aT}, B_d = (1 − e^{−aT})/a (Franklin–Powell–Workman §6.3)
  const double a = 3.0, T = 0.1;
  const Matrix one = Matrix::Ones(1, 1);
  const StateSpace d = c2d(StateSpace(-a * one, one, one, 0 * one), T);
  EXPECT_EQ(d.Ts(), T);
  EXPECT_NEAR(d.A()(0, 0), std::exp(-a * T), kAnalyticTol);
  EXPECT_NEAR(d.B()(0, 0), (1 - std::exp(-a * T)) / a, kAnalyticTol);
  EXPECT_EQ(d.C()(0, 0), 1.0);
}

TEST(C2dZoh, DoubleIntegratorClosedForm) {
  // 1/s²: A_d = [1 T; 0 1], B_d = [T²/2; T]
  Matrix A(2, 2), B(2, 1), C(1, 2);
  A << 0, 1, 0, 0;
  B << 0, 1;
  C << 1, 0;
  const double T = 0.5;
  const StateSpace d = c2d(StateSpace(A, B, C, Matrix::Zero(1, 1)), T);
  EXPECT_NEAR(d.A()(0, 1), T, kAnalyticTol);
  EXPECT_NEAR(d.A()(0, 0), 1.0, kAnalyticTol);
  EXPECT_NEAR(d.B()(0, 0), T * T / 2, kAnalyticTol);
  EXPECT_NEAR(d.B()(1, 0), T, kAnalyticTol);
}

TEST(C2dFoh, IntegratorBecomesTrapezoidalRule) {
  // the triangle hold of 1/s is exactly the trapezoidal rule (T/2)(z + 1)/(z − 1)
  const Matrix one = Matrix::Ones(1, 1);
  const double T = 0.2;
  const StateSpace d = c2d(StateSpace(0 * one, one, one, 0 * one), T, DiscretizationMethod::kFoh);
  for (double w : {0.3, 1.0, 7.0}) {
    const Complex z = std::polar(1.0, w * T);
    const Complex expected = T / 2 * (z + 1.0) / (z - 1.0);
    EXPECT_LT(std::abs(evaluate(d, z)(0, 0) - expected), kAnalyticTol * std::abs(expected));
  }
}

// G_d(z) = G(k (z − 1)/(z + 1)) for all z: the definition of the bilinear map
void expect_bilinear_identity(const StateSpace& sys, const StateSpace& d, double k) {
  for (double w : {0.01, 0.5, 3.0, 20.0}) {
    const Complex z = std::polar(1.0, w * d.Ts());
    const Complex s = k * (z - 1.0) / (z + 1.0);
    const ComplexMatrix Gd = evaluate(d, z), Gc = evaluate(sys, s);
    EXPECT_LT((Gd - Gc).cwiseAbs().maxCoeff(), kIdentityTol * Gc.cwiseAbs().maxCoeff()) << w;
  }
}

TEST(C2dTustin, BilinearIdentityOnRandomMimo) {
  const double T = 0.05;
  for (unsigned seed : {1u, 2u}) {
    const StateSpace sys = test::random_stable_system(8, 3, 2, seed);
    expect_bilinear_identity(sys, c2d(sys, T, DiscretizationMethod::kTustin), 2.0 / T);
  }
}

TEST(C2dTustin, PrewarpMatchesAtTheGivenFrequency) {
  const double T = 0.1, w0 = 10.0;
  const StateSpace sys = test::random_stable_system(4, 1, 1, 3);
  const StateSpace d = c2d(sys, T, DiscretizationMethod::kTustin, w0);
  expect_bilinear_identity(sys, d, w0 / std::tan(w0 * T / 2));
  // at ω0 itself the discrete and continuous responses coincide
  const Complex gd = evaluate(d, std::polar(1.0, w0 * T))(0, 0);
  const Complex gc = evaluate(sys, Complex(0, w0))(0, 0);
  EXPECT_LT(std::abs(gd - gc), kIdentityTol * std::abs(gc));
}

TEST(C2d, LowFrequencyResponseApproachesTheContinuousOne) {
  // for ωT ≪ 1 every hold matches G(jω) to O(ωT)
  const double T = 1e-3;
  const StateSpace sys = test::random_stable_system(10, 2, 2, 4);
  const Vector w = log_frequency_grid(1e-3, 1e-1, 5);
  for (auto m :
       {DiscretizationMethod::kZoh, DiscretizationMethod::kFoh, DiscretizationMethod::kTustin})
    EXPECT_LT(test::relative_response_difference(c2d(sys, T, m), sys, w), 1e-3) << to_string(m);
}

TEST(C2d, InvalidArgumentsAreRefused) {
  const StateSpace sys = test::random_stable_system(2, 1, 1, 5);
  EXPECT_THROW(c2d(sys, 0.0), InvalidInput);
  EXPECT_THROW(c2d(sys, -1.0), InvalidInput);
  EXPECT_THROW(c2d(sys, std::nan("")), InvalidInput);
  EXPECT_THROW(c2d(c2d(sys, 0.1), 0.1), InvalidInput);                         // already discrete
  EXPECT_THROW(c2d(sys, 0.1, DiscretizationMethod::kZoh, 1.0), InvalidInput);  // prewarp w/o tustin
  EXPECT_THROW(c2d(sys, 0.1, DiscretizationMethod::kTustin, std::numbers::pi / 0.1), InvalidInput);
  EXPECT_THROW(c2d(sys, 0.1, DiscretizationMethod::kTustin, -1.0), InvalidInput);
  // a pole at s = 2/T makes I − A T/2 singular
  const Matrix one = Matrix::Ones(1, 1);
  EXPECT_THROW(c2d(StateSpace(20 * one, one, one, 0 * one), 0.1, DiscretizationMethod::kTustin),
               InvalidInput);
  EXPECT_THROW(discretization_method_from_string("matched"), InvalidInput);
}

// The exponential's relative error grows like ε·‖A‖·Ts (one doubling of the rounding error per
// squaring): on G = 1/(s + 1), B_d = 1 − e^{−Ts} analytically, and the error of zoh and foh's
// DC gain C·(I − A_d)⁻¹·B_d + D_d = 1 stays within kLimitTol up to the largest accepted Ts
// (‖A‖₁·Ts = 1e-8/ε). Beyond it, the Ts is refused naming the bound (issue 17: at Ts = 1e20 the
// answer was B_d = 0 with exit 0).
TEST(C2d, AccuracyLimitOnNormTimesTs) {
  constexpr double kLimitTol = 1e-8;  // the accuracy the bound is chosen for
  const double limit = 1e-8 / std::numeric_limits<double>::epsilon();
  const Matrix one = Matrix::Ones(1, 1);
  const StateSpace lag(-one, one, one, 0 * one);
  for (double ts : {1.0, 1e3, 1e6, 0.99 * limit}) {
    const StateSpace d = c2d(lag, ts);
    EXPECT_NEAR(d.B()(0, 0), -std::expm1(-ts), kLimitTol) << "Ts " << ts;
    const StateSpace f = c2d(lag, ts, DiscretizationMethod::kFoh);
    const double dc = (f.C() * (Matrix::Identity(1, 1) - f.A()).inverse() * f.B() + f.D())(0, 0);
    EXPECT_NEAR(dc, 1.0, kLimitTol) << "Ts " << ts;
  }
  for (double ts : {1.01 * limit, 1e20}) {
    try {
      c2d(lag, ts);
      FAIL() << "accepted Ts " << ts;
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find("Ts too large for this system"), std::string::npos)
          << e.what();
    }
  }
}

TEST(C2d, StaticGainStaysStatic) {
  const StateSpace g = StateSpace::gain(Matrix::Constant(2, 3, 1.5));
  for (auto m :
       {DiscretizationMethod::kZoh, DiscretizationMethod::kFoh, DiscretizationMethod::kTustin}) {
    const StateSpace d = c2d(g, 0.1, m);
    EXPECT_EQ(d.nx(), 0);
    EXPECT_EQ(d.D(), g.D());
    EXPECT_EQ(d.Ts(), 0.1);
  }
}

}  // namespace
}  // namespace maglev::lti
