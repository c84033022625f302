// Tests of norms::h2_norm: analytic values, Octave's norm(sys, 2) on published systems, the
// infinite cases, and invariance under badly scaled state coordinates.
#include "norms/h2_norm.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "lti/system_json.h"

namespace maglev::norms {
namespace {

using lti::StateSpace;
constexpr double kInf = std::numeric_limits<double>::infinity();
// Bartels–Stewart is backward stable: the Gramian's trace is good to ~n·ε·cond; the systems
// below have cond ≲ 1e3, so 1e-10 relative is ample and far below any modelling difference.
constexpr double kRel = 1e-10;

StateSpace second_order(double wn, double zeta) {
  Matrix A(2, 2), B(2, 1), C(1, 2);
  A << 0, 1, -wn * wn, -2 * zeta * wn;
  B << 0, 1;
  C << wn * wn, 0;
  return StateSpace(A, B, C, Matrix::Zero(1, 1));
}

TEST(H2Norm, FirstOrder) {
  // 1/(s + 1): (1/2π)∫ dω/(ω² + 1) = 1/2, so ‖G‖₂ = 1/√2 (analytic; Octave's norm.m test
  // block: ss(-1,1,1,0) → 0.7071).
  const StateSpace s(Matrix::Constant(1, 1, -1.0), Matrix::Constant(1, 1, 1.0),
                     Matrix::Constant(1, 1, 1.0), Matrix::Zero(1, 1));
  const auto r = h2_norm(s);
  ASSERT_EQ(r.status, Status::kSolved) << r.message;
  EXPECT_NEAR(r.norm, std::sqrt(0.5), kRel);
}

TEST(H2Norm, SecondOrderLightlyDamped) {
  // ω_n²/(s² + 2ζω_n s + ω_n²): ‖G‖₂² = ω_n/(4ζ) (analytic, e.g. from the Gramian by hand).
  for (double zeta : {0.5, 1e-3, 1e-6}) {
    const double wn = 3.0;
    const auto r = h2_norm(second_order(wn, zeta));
    ASSERT_EQ(r.status, Status::kSolved) << r.message;
    const double expected = std::sqrt(wn / (4 * zeta));
    EXPECT_NEAR(r.norm, expected, 1e-8 * expected) << "zeta = " << zeta;
  }
}

TEST(H2Norm, DiscreteFirstOrder) {
  // 1/(z − a): h_k = a^{k−1} for k ≥ 1, Σ h_k² = 1/(1 − a²) (analytic); with D = d the energy
  // gains d².
  const double a = 0.9, d = 0.5;
  const StateSpace s(Matrix::Constant(1, 1, a), Matrix::Constant(1, 1, 1.0),
                     Matrix::Constant(1, 1, 1.0), Matrix::Constant(1, 1, d), 0.01);
  const auto r = h2_norm(s);
  ASSERT_EQ(r.status, Status::kSolved) << r.message;
  EXPECT_NEAR(r.norm, std::sqrt(1.0 / (1 - a * a) + d * d), kRel);
}

TEST(H2Norm, PublishedSystemsAgainstOctave) {
  // Octave 8, control package: d = jsondecode(fileread('sys.json'));
  // norm(ss(d.A, d.B, d.C, d.D[, d.Ts]), 2) printed with %.15g.
  struct Case {
    const char* name;
    double h2;
  };
  for (const Case c :
       {Case{"pycontrol_sysnorm", 2.23746182181031}, Case{"octave_tests", 1.25271404833931},
        Case{"slicot_ab13dd_ab13cd", 526.782688886775}}) {
    const StateSpace s =
        lti::read_system_file(std::string(MAGLEV_TEST_DATA) + "/hinfnorm/" + c.name + "/sys.json");
    const auto r = h2_norm(s);
    ASSERT_EQ(r.status, Status::kSolved) << c.name << ": " << r.message;
    // Octave prints 15 digits; its own Lyapunov solution is accurate to ~1e-13 here.
    EXPECT_NEAR(r.norm, c.h2, 1e-12 * c.h2 + 1e-13) << c.name;
  }
}

TEST(H2Norm, InfiniteCases) {
  // D ≠ 0 in continuous time: infinite.
  const StateSpace d(Matrix::Constant(1, 1, -1.0), Matrix::Constant(1, 1, 1.0),
                     Matrix::Constant(1, 1, 1.0), Matrix::Constant(1, 1, 1.0));
  const auto rd = h2_norm(d);
  EXPECT_EQ(rd.status, Status::kSolved);
  EXPECT_EQ(rd.norm, kInf);
  // Unstable: infinite, assumption violated.
  const StateSpace u(Matrix::Constant(1, 1, 1.0), Matrix::Constant(1, 1, 1.0),
                     Matrix::Constant(1, 1, 1.0), Matrix::Zero(1, 1));
  const auto ru = h2_norm(u);
  EXPECT_EQ(ru.status, Status::kAssumptionViolated);
  EXPECT_EQ(ru.norm, kInf);
  EXPECT_FALSE(ru.stable);
  // Discrete pole on the unit circle.
  const StateSpace c(Matrix::Constant(1, 1, 1.0), Matrix::Constant(1, 1, 1.0),
                     Matrix::Constant(1, 1, 1.0), Matrix::Zero(1, 1), 0.1);
  EXPECT_EQ(h2_norm(c).status, Status::kAssumptionViolated);
}

TEST(H2Norm, BadlyScaledCoordinates) {
  // x → T x, T = diag(1e-5, 1e5): G and hence ‖G‖₂ are unchanged.
  const StateSpace s = second_order(2.0, 0.01);
  Matrix T = Matrix::Zero(2, 2);
  T(0, 0) = 1e-5;
  T(1, 1) = 1e5;
  const Matrix Ti = T.inverse();
  const auto r0 = h2_norm(s);
  const auto r1 = h2_norm(StateSpace(Ti * s.A() * T, Ti * s.B(), s.C() * T, s.D()));
  ASSERT_EQ(r1.status, Status::kSolved) << r1.message;
  EXPECT_NEAR(r1.norm, r0.norm, 1e-9 * r0.norm);
}

}  // namespace
}  // namespace maglev::norms
