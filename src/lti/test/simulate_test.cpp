#include "lti/simulate.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/errors.h"
#include "lti/discretize.h"
#include "lti/test/lti_test_support.h"

namespace maglev::lti {
namespace {

constexpr double kAnalyticTol = 1e-14;  // closed forms of first order, a few ε

Vector uniform_time(int N, double dt, double t0 = 0.0) {
  Vector t(N);
  for (int k = 0; k < N; ++k) t(k) = t0 + dt * k;
  return t;
}

TEST(Lsim, RampThroughIntegratorZohAndFoh) {
  // 1/s driven by u(t) = t sampled at t_k = k·Δ:
  //   foh (exact for a ramp): y(t_k) = t_k²/2;  zoh (staircase): y(t_k) = Δ² k(k − 1)/2
  const Matrix z = Matrix::Zero(1, 1), one = Matrix::Ones(1, 1);
  const StateSpace integrator(z, one, one, z);
  const double dt = 0.1;
  const Vector t = uniform_time(11, dt);
  const Matrix U = t;
  const SimulationResult f = lsim(integrator, t, U, Vector(), InputHold::kFoh);
  const SimulationResult h = lsim(integrator, t, U, Vector(), InputHold::kZoh);
  for (int k = 0; k < 11; ++k) {
    EXPECT_NEAR(f.y(k, 0), t(k) * t(k) / 2, kAnalyticTol) << k;
    EXPECT_NEAR(h.y(k, 0), dt * dt * k * (k - 1) / 2, kAnalyticTol) << k;
  }
}

TEST(Lsim, FreeResponseFromInitialState) {
  // ẋ = −2x, x0 = 3: y = 3 e^{−2t}, for any hold (no input)
  const Matrix one = Matrix::Ones(1, 1);
  const StateSpace sys(-2 * one, one, one, 0 * one);
  const Vector t = uniform_time(20, 0.05, 1.0);  // a start time other than 0
  Vector x0(1);
  x0 << 3.0;
  const SimulationResult r = lsim(sys, t, Matrix::Zero(20, 1), x0);
  for (int k = 0; k < 20; ++k)
    EXPECT_NEAR(r.y(k, 0), 3 * std::exp(-2 * 0.05 * k), kAnalyticTol) << k;
  EXPECT_EQ(r.x(0, 0), 3.0);
  EXPECT_EQ(r.t(5), t(5));
}

TEST(Lsim, DirectFeedthroughAndDiscreteRecursion) {
  // x[k+1] = 0.5 x[k] + u[k], y = x + 2u with u = 1: x = 0, 1, 1.5, 1.75 (hand-worked)
  const Matrix one = Matrix::Ones(1, 1);
  const StateSpace sys(0.5 * one, one, one, 2 * one, 0.2);
  const SimulationResult r = lsim(sys, uniform_time(4, 0.2), Matrix::Ones(4, 1));
  const double expected[] = {2, 3, 3.5, 3.75};
  for (int k = 0; k < 4; ++k) EXPECT_EQ(r.y(k, 0), expected[k]);
}

TEST(Lsim, ContinuousZohEqualsTheZohDiscretizedSystem) {
  // invariant: lsim of a continuous system with zoh = the recursion of c2d(sys, Δ, zoh)
  const StateSpace sys = test::random_stable_system(12, 2, 3, 8, 0.5);
  const double dt = 0.01;
  const Vector t = uniform_time(50, dt);
  Matrix U(50, 2);
  for (int k = 0; k < 50; ++k) U.row(k) << std::sin(0.3 * k), std::cos(0.1 * k);
  const SimulationResult c = lsim(sys, t, U);
  const SimulationResult d = lsim(c2d(sys, dt), t, U);
  EXPECT_LT((c.y - d.y).cwiseAbs().maxCoeff(), 1e-12 * d.y.cwiseAbs().maxCoeff());
}

TEST(Lsim, FohEqualsTheFohDiscretizedSystemExceptForTheStateCoordinates) {
  // c2d foh uses ξ = x − Γ2 u; its outputs are the same as lsim's with foh
  const StateSpace sys = test::random_stable_system(6, 2, 2, 9, 0.5);
  const double dt = 0.02;
  const Vector t = uniform_time(40, dt);
  Matrix U(40, 2);
  for (int k = 0; k < 40; ++k) U.row(k) << std::sin(0.2 * k), 1.0;
  const SimulationResult c = lsim(sys, t, U, Vector(), InputHold::kFoh);
  // ξ0 = x0 − Γ2 u0 with x0 = 0
  const HoldMatrices h = hold_matrices(sys.A(), sys.B(), dt, true);
  const Vector xi0 = -h.Gamma2 * U.row(0).transpose();
  const SimulationResult d = lsim(c2d(sys, dt, DiscretizationMethod::kFoh), t, U, xi0);
  EXPECT_LT((c.y - d.y).cwiseAbs().maxCoeff(), 1e-12 * d.y.cwiseAbs().maxCoeff());
}

TEST(Lsim, DecimalTimesCountAsUniform) {
  // 0, 0.1, 0.2, ... written in decimal are not exactly uniform in binary
  Vector t(5);
  t << 0.0, 0.1, 0.2, 0.30000000000000004, 0.4;
  EXPECT_EQ(first_nonuniform_sample(t), -1);
  t(3) = 0.35;
  EXPECT_EQ(first_nonuniform_sample(t), 3);
  t << 0.0, 0.1, 0.1, 0.3, 0.4;
  EXPECT_EQ(first_nonuniform_sample(t), 2);
}

TEST(Lsim, InvalidInputsAreRefused) {
  const Matrix one = Matrix::Ones(1, 1);
  const StateSpace sys(-one, one, one, 0 * one);
  const Vector t = uniform_time(3, 0.1);
  EXPECT_THROW(lsim(sys, t, Matrix::Ones(2, 1)), InvalidInput);  // rows ≠ samples
  EXPECT_THROW(lsim(sys, t, Matrix::Ones(3, 2)), InvalidInput);  // columns ≠ inputs
  EXPECT_THROW(lsim(sys, t, Matrix::Ones(3, 1), Vector::Ones(2)), InvalidInput);  // x0 size
  Matrix U = Matrix::Ones(3, 1);
  U(1, 0) = std::nan("");
  EXPECT_THROW(lsim(sys, t, U), InvalidInput);
  Vector bad = t;
  bad(2) = 0.25;
  EXPECT_THROW(lsim(sys, bad, Matrix::Ones(3, 1)), InvalidInput);  // non-uniform
  EXPECT_THROW(lsim(sys, Vector(0), Matrix::Ones(0, 1)), InvalidInput);
  const StateSpace d(0.5 * one, one, one, 0 * one, 0.2);
  EXPECT_THROW(lsim(d, t, Matrix::Ones(3, 1)), InvalidInput);  // step 0.1 ≠ Ts 0.2
  EXPECT_THROW(lsim(d, uniform_time(3, 0.2), Matrix::Ones(3, 1), Vector(), InputHold::kFoh),
               InvalidInput);
  EXPECT_THROW(input_hold_from_string("cubic"), InvalidInput);
}

TEST(Lsim, OneSampleIsJustTheOutputEquation) {
  const StateSpace sys = test::random_stable_system(3, 2, 2, 10);
  Vector t(1);
  t << 0.0;
  const Vector x0 = Vector::LinSpaced(3, 1, 3);
  const SimulationResult r = lsim(sys, t, Matrix::Ones(1, 2), x0);
  const Vector expected = sys.C() * x0 + sys.D() * Vector::Ones(2);
  EXPECT_LT((r.y.row(0).transpose() - expected).norm(), 1e-14 * expected.norm());
}

}  // namespace
}  // namespace maglev::lti
