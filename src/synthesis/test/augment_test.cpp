// Tests of synthesis::augw and synthesis::makeweight: the augmented plant against the
// interconnection built by hand in the frequency domain, the closed loop F_l(P, K) against
// [W1 S; W2 K S; W3 T], MIMO and omitted weights, errors, and the shipped mixed-sensitivity
// plants of ../shared/cases/hinfsyn (tests/data/augw/README.md).
#include "synthesis/augment.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/errors.h"
#include "lti/frequency_response.h"
#include "lti/interconnect.h"
#include "lti/system_json.h"
#include "lti/transfer_function.h"
#include "synthesis/hinf_synthesis.h"

namespace maglev::synthesis {
namespace {

using lti::StateSpace;

// Frequency responses of small, well-conditioned systems (cond(jωI − A) ≲ 1e4 at the test
// frequencies) agree to ~1e-12 relative; 1e-9 leaves room and still catches any sign or block
// error, which is O(1).
constexpr double kRel = 1e-9;

StateSpace tf(std::initializer_list<double> num, std::initializer_list<double> den) {
  lti::Polynomial n(static_cast<Eigen::Index>(num.size())),
      d(static_cast<Eigen::Index>(den.size()));
  Eigen::Index i = 0;
  for (double v : num) n(i++) = v;
  i = 0;
  for (double v : den) d(i++) = v;
  return lti::to_state_space(lti::TransferFunction::siso(n, d));
}

ComplexMatrix at(const StateSpace& s, double w) { return lti::evaluate(s, Complex(0.0, w)); }

void expect_close(const ComplexMatrix& a, const ComplexMatrix& b, const std::string& what) {
  ASSERT_EQ(a.rows(), b.rows()) << what;
  ASSERT_EQ(a.cols(), b.cols()) << what;
  EXPECT_LE((a - b).norm(), kRel * std::max(1.0, b.norm())) << what << "\n" << a << "\nvs\n" << b;
}

const std::vector<double> kFrequencies{0.0, 0.03, 0.7, 1.0, 4.0, 55.0};

TEST(Makeweight, GainsAtZeroCrossoverAndInfinity) {
  // W(0) = dcgain, W(∞) = hfgain, |W(j·freq)| = mag: the definition of MATLAB's makeweight.
  struct C {
    double d, w, h, m;
  };
  for (const C c : {C{10, 1, 0.1, 1}, C{1e-3, 10, 10, 1}, C{0.1, 5, 10, 2}, C{100, 0.5, 0.5, 3}}) {
    const StateSpace W = makeweight(c.d, c.w, c.h, c.m);
    // W(0) = h + a(d − h)/a cancels down from max(d, h): absolute rounding ~ε·max(d, h).
    EXPECT_NEAR(at(W, 0.0)(0, 0).real(), c.d, 1e-12 * std::max(c.d, c.h));
    EXPECT_NEAR(W.D()(0, 0), c.h, 1e-15);
    EXPECT_NEAR(std::abs(at(W, c.w)(0, 0)), c.m, 1e-12 * c.m);
    EXPECT_LT(W.A()(0, 0), 0.0);  // stable
  }
  // The Julia case's weights (tests/data/augw/README.md): makeweight(10, 1, 0.1) has its pole at
  // −0.1 and 0.01·makeweight(1e-3, 10, 10) at −99.49879346007116, as in the shipped P.json.
  EXPECT_NEAR(makeweight(10, 1, 0.1).A()(0, 0), -0.1, 1e-15);
  EXPECT_NEAR(makeweight(1e-3, 10, 10).A()(0, 0), -99.49879346007116, 1e-12);
}

TEST(Makeweight, RejectsGainsOnTheSameSideOfMag) {
  EXPECT_THROW(makeweight(0.5, 1, 0.9), InvalidInput);
  EXPECT_THROW(makeweight(2, 1, 3), InvalidInput);
  EXPECT_THROW(makeweight(1, 1, 10), InvalidInput);
  EXPECT_THROW(makeweight(0.1, 0, 10), InvalidInput);
  EXPECT_THROW(makeweight(-0.1, 1, 10), InvalidInput);
}

// Shared SISO test systems.
StateSpace plant() { return tf({2.0, 1.0}, {1.0, 0.6, 4.0}); }  // (2s + 1)/(s² + 0.6s + 4)
StateSpace w1() { return tf({0.5, 2.0}, {1.0, 0.02}); }         // low-pass W_S
StateSpace w2() { return tf({1.0, 0.1}, {0.01, 1.0}); }         // high-pass W_KS
StateSpace w3() { return makeweight(0.01, 20.0, 10.0); }        // high-pass W_T

TEST(Augw, MatchesTheInterconnectionBuiltByHand) {
  // P = [W1 −W1G; 0 W2; 0 W3G; I −G] (MATLAB augw), evaluated block by block.
  const StateSpace G = plant(), W1 = w1(), W2 = w2(), W3 = w3();
  const AugmentedPlant a = augw(G, W1, W2, W3);
  EXPECT_EQ(a.nmeas, 1);
  EXPECT_EQ(a.ncon, 1);
  EXPECT_EQ(a.P.nu(), 2);
  EXPECT_EQ(a.P.ny(), 4);
  EXPECT_EQ(a.P.nx(), G.nx() + W1.nx() + W2.nx() + W3.nx());
  for (double w : kFrequencies) {
    const Complex g = at(G, w)(0, 0), s1 = at(W1, w)(0, 0), s2 = at(W2, w)(0, 0),
                  s3 = at(W3, w)(0, 0);
    ComplexMatrix expected(4, 2);
    expected << s1, -s1 * g, 0.0, s2, 0.0, s3 * g, 1.0, -g;
    expect_close(at(a.P, w), expected, "w = " + std::to_string(w));
  }
}

TEST(Augw, ClosedLoopIsTheWeightedSensitivities) {
  // F_l(P, K) = [W1 S; W2 K S; W3 T], S = 1/(1 + GK), T = GK/(1 + GK), for a dynamic K.
  const StateSpace G = plant(), W1 = w1(), W2 = w2(), W3 = w3();
  const StateSpace K = tf({3.0, 1.0}, {1.0, 5.0});
  const AugmentedPlant a = augw(G, W1, W2, W3);
  const StateSpace N = lti::lft(a.P, K, a.nmeas, a.ncon);
  for (double w : kFrequencies) {
    const Complex g = at(G, w)(0, 0), k = at(K, w)(0, 0);
    const Complex S = 1.0 / (1.0 + g * k), T = g * k * S;
    ComplexMatrix expected(3, 1);
    expected << at(W1, w)(0, 0) * S, at(W2, w)(0, 0) * k * S, at(W3, w)(0, 0) * T;
    expect_close(at(N, w), expected, "w = " + std::to_string(w));
  }
}

TEST(Augw, MimoPlantWithSisoAndMimoWeights) {
  // G 2×2; W1 SISO (applied as W1·I₂), W2 a 2×2 static gain, W3 a 1×2 (combining outputs).
  const StateSpace g11 = plant(), g12 = tf({1.0}, {1.0, 2.0}), g21 = tf({0.5}, {1.0, 0.3}),
                   g22 = tf({1.0, 0.0}, {1.0, 1.0, 1.0});
  const StateSpace G = lti::stack_outputs(lti::stack_inputs(g11, g12), lti::stack_inputs(g21, g22));
  Matrix W2m(2, 2);
  W2m << 0.1, 0.02, 0.0, 0.3;
  const StateSpace W1 = w1(), W2 = StateSpace::gain(W2m);
  const StateSpace W3 = lti::stack_inputs(w3(), tf({2.0}, {1.0, 4.0}));
  const AugmentedPlant a = augw(G, W1, W2, W3);
  EXPECT_EQ(a.nz1, 2);
  EXPECT_EQ(a.nz2, 2);
  EXPECT_EQ(a.nz3, 1);
  EXPECT_EQ(a.nmeas, 2);
  EXPECT_EQ(a.ncon, 2);
  ASSERT_EQ(a.P.ny(), 2 + 2 + 1 + 2);
  ASSERT_EQ(a.P.nu(), 2 + 2);
  for (double w : kFrequencies) {
    const ComplexMatrix Gw = at(G, w), W1w = at(W1, w)(0, 0) * ComplexMatrix::Identity(2, 2),
                        W2w = W2m.cast<Complex>(), W3w = at(W3, w);
    ComplexMatrix expected = ComplexMatrix::Zero(7, 4);
    expected.block(0, 0, 2, 2) = W1w;
    expected.block(0, 2, 2, 2) = -W1w * Gw;
    expected.block(2, 2, 2, 2) = W2w;
    expected.block(4, 2, 1, 2) = W3w * Gw;
    expected.block(5, 0, 2, 2) = ComplexMatrix::Identity(2, 2);
    expected.block(5, 2, 2, 2) = -Gw;
    expect_close(at(a.P, w), expected, "w = " + std::to_string(w));
  }
}

TEST(Augw, OmittedWeightsDropTheirOutputs) {
  const StateSpace G = plant();
  const AugmentedPlant a = augw(G, w1(), std::nullopt, std::nullopt);
  EXPECT_EQ(a.nz1, 1);
  EXPECT_EQ(a.nz2, 0);
  EXPECT_EQ(a.nz3, 0);
  EXPECT_EQ(a.P.ny(), 2);
  EXPECT_EQ(a.P.nx(), G.nx() + 1);
  const AugmentedPlant b = augw(G, std::nullopt, std::nullopt, w3());
  EXPECT_EQ(b.P.ny(), 2);
  for (double w : kFrequencies) {
    const Complex g = at(G, w)(0, 0);
    ComplexMatrix expected(2, 2);
    expected << 0.0, at(w3(), w)(0, 0) * g, 1.0, -g;
    expect_close(at(b.P, w), expected, "w = " + std::to_string(w));
  }
}

TEST(Augw, RejectsMismatchedWeights) {
  const StateSpace G = plant();
  Matrix two(1, 2);
  two << 1, 1;
  EXPECT_THROW(augw(G, StateSpace::gain(two), std::nullopt, std::nullopt), InvalidInput);
  EXPECT_THROW(augw(G, std::nullopt, std::nullopt, std::nullopt), InvalidInput);
  const StateSpace Wd(Matrix::Constant(1, 1, 0.5), Matrix::Constant(1, 1, 1.0),
                      Matrix::Constant(1, 1, 1.0), Matrix::Zero(1, 1), 0.1);
  EXPECT_THROW(augw(G, Wd, std::nullopt, std::nullopt), InvalidInput);
}

// The shipped mixed-sensitivity plants rebuilt from their sources' G and weights
// (tests/data/augw/README.md): equal frequency responses, since P is unique only up to a change
// of state coordinates.
void expect_plant_matches(const std::string& name, const StateSpace& G, const StateSpace& W1,
                          const StateSpace& W2) {
  const StateSpace shipped =
      lti::read_system_file(std::string(MAGLEV_TEST_DATA) + "/augw/" + name + "/P.json");
  const AugmentedPlant a = augw(G, W1, W2, std::nullopt);
  ASSERT_EQ(a.P.ny(), shipped.ny()) << name;
  ASSERT_EQ(a.P.nu(), shipped.nu()) << name;
  EXPECT_EQ(a.P.nx(), shipped.nx()) << name;
  for (double w : {0.0, 1e-3, 0.1, 1.0, 7.0, 30.0, 1e3}) {
    // The shipped files print 16 significant digits: agreement to ~1e-13 relative is expected.
    expect_close(at(a.P, w), at(shipped, w), name + " at w = " + std::to_string(w));
  }
}

TEST(Augw, RebuildsSkogestadExample211) {
  // G = 200/((10s + 1)(0.05s + 1)²), W1 = (s/M + ω_B)/(s + ω_B A), M = 1.5, ω_B = 10, A = 1e-4,
  // W2 = 1 (Skogestad & Postlethwaite Example 2.11, as in python-control's robust_test.py).
  const StateSpace G = tf({200.0}, {0.025, 1.0025, 10.1, 1.0});
  const double M = 1.5, wb = 10.0, A = 1e-4;
  const StateSpace W1 = tf({1.0 / M, wb}, {1.0, wb * A});
  expect_plant_matches("hinf_skogestad_ex2_11_mixsyn", G, W1, StateSpace::gain(Matrix::Ones(1, 1)));
  // The MIT OCW variant (RobustAndOptimalControl.jl test_hinf_design.jl): W_U = 0.1.
  expect_plant_matches("hinf_mit_ocw_mixsyn_WU0p1", G, W1,
                       StateSpace::gain(Matrix::Constant(1, 1, 0.1)));
}

TEST(Augw, PartitionAndSynthesisOnSkogestadExample211) {
  // The partition: D21 = I (y = w − Gu), D12 = [−D1·D_G; D2] = [0; 1] here (G strictly proper),
  // D11 = [D1; 0]. Then H∞ synthesis on the rebuilt plants reaches the published optima
  // (meta.json of ../shared/cases/hinfsyn/<case>) to 2e-4, twice the synthesis tolerance 1e-4 —
  // the rebuilt plants are the same problems, not only the same P(jω).
  const StateSpace G = tf({200.0}, {0.025, 1.0025, 10.1, 1.0});
  const StateSpace W1 = tf({1.0 / 1.5, 10.0}, {1.0, 10.0 * 1e-4});
  const GeneralizedPlant P =
      to_generalized_plant(augw(G, W1, StateSpace::gain(Matrix::Ones(1, 1)), std::nullopt));
  EXPECT_EQ(P.nw(), 1);
  EXPECT_EQ(P.nu(), 1);
  EXPECT_EQ(P.nz(), 2);
  EXPECT_EQ(P.ny(), 1);
  EXPECT_EQ(P.D21()(0, 0), 1.0);
  EXPECT_EQ(P.D12()(0, 0), 0.0);
  EXPECT_EQ(P.D12()(1, 0), 1.0);
  EXPECT_NEAR(P.D11()(0, 0), 1.0 / 1.5, 1e-15);
  const HinfResult r = hinf_synthesis(P);
  ASSERT_TRUE(has_solution(r.status)) << r.message;
  EXPECT_NEAR(r.gamma, 1.365925215, 2e-4 * 1.365925215);
  // The other two rebuilt plants against their published optima (meta.json of each case).
  const StateSpace Gj = tf({1.0}, {1.0, 0.1, 1.0});
  const StateSpace wu = makeweight(1e-3, 10, 10);
  const StateSpace Wu(wu.A(), wu.B(), 0.01 * wu.C(), 0.01 * wu.D());
  const HinfResult rj =
      hinf_synthesis(to_generalized_plant(augw(Gj, makeweight(10, 1, 0.1), Wu, std::nullopt)));
  ASSERT_TRUE(has_solution(rj.status)) << rj.message;
  EXPECT_NEAR(rj.gamma, 0.312434301, 2e-4 * 0.312434301);
  const HinfResult rm = hinf_synthesis(to_generalized_plant(
      augw(G, W1, StateSpace::gain(Matrix::Constant(1, 1, 0.1)), std::nullopt)));
  ASSERT_TRUE(has_solution(rm.status)) << rm.message;
  EXPECT_NEAR(rm.gamma, 0.923399336, 2e-4 * 0.923399336);
}

TEST(Augw, RebuildsTheJuliaManualMixsyn) {
  // P = 1/(s² + 0.1s + 1), We = makeweight(10, 1, 0.1), Wu = 0.01·makeweight(1e-3, 10, 10)
  // (RobustAndOptimalControl.jl test/test_manual_hinf.jl).
  const StateSpace G = tf({1.0}, {1.0, 0.1, 1.0});
  const StateSpace We = makeweight(10, 1, 0.1);
  const StateSpace wu = makeweight(1e-3, 10, 10);
  const StateSpace Wu(wu.A(), wu.B(), 0.01 * wu.C(), 0.01 * wu.D());
  expect_plant_matches("hinf_julia_manual_mixsyn", G, We, Wu);
}

}  // namespace
}  // namespace maglev::synthesis
