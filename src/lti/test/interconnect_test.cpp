#include "lti/interconnect.h"

#include <gtest/gtest.h>

#include <limits>

#include "core/errors.h"
#include "lti/analysis.h"
#include "lti/frequency_response.h"
#include "lti/test/lti_test_support.h"

namespace maglev::lti {
namespace {

// responses of interconnections of ≤ 12 states against the same algebra done on G(jω) directly:
// a few hundred ε times the condition of the inversions involved
constexpr double kTol = 1e-10;

const Vector& grid() {
  static const Vector w = log_frequency_grid(1e-2, 1e2, 25);
  return w;
}

// G(jω) for each ω, the reference algebra is done on these
std::vector<ComplexMatrix> H(const StateSpace& G) { return frequency_response(G, grid()); }

TEST(Series, IsTheProductG2G1) {
  const StateSpace G1 = test::random_stable_system(3, 2, 3, 1),
                   G2 = test::random_stable_system(4, 3, 2, 2);
  const auto h1 = H(G1), h2 = H(G2), hs = H(series(G1, G2));
  std::vector<ComplexMatrix> ref;
  for (std::size_t k = 0; k < h1.size(); ++k) ref.push_back(h2[k] * h1[k]);
  EXPECT_LT(test::relative_response_difference(hs, ref), kTol);
  EXPECT_THROW(series(G1, G1), InvalidInput);  // 3 outputs into 2 inputs
}

TEST(Parallel, IsTheSum) {
  const StateSpace G1 = test::random_stable_system(3, 2, 2, 3),
                   G2 = test::random_stable_system(2, 2, 2, 4);
  const auto h1 = H(G1), h2 = H(G2), hp = H(parallel(G1, G2));
  std::vector<ComplexMatrix> ref;
  for (std::size_t k = 0; k < h1.size(); ++k) ref.push_back(h1[k] + h2[k]);
  EXPECT_LT(test::relative_response_difference(hp, ref), kTol);
}

TEST(Feedback, IntegratorInUnityNegativeFeedbackIsFirstOrderLag) {
  // 1/s with −1 feedback: 1/(s + 1), pole −1 (analytic)
  const Matrix z = Matrix::Zero(1, 1), one = Matrix::Ones(1, 1);
  const StateSpace cl = feedback(StateSpace(z, one, one, z));
  EXPECT_NEAR(cl.A()(0, 0), -1.0, 1e-15);
  const StateSpace pos = feedback(StateSpace(z, one, one, z), FeedbackSign::kPositive);
  EXPECT_NEAR(pos.A()(0, 0), 1.0, 1e-15);
}

TEST(Feedback, GeneralHBothSignsMatchTheFormula) {
  // y = (I − σ G H)⁻¹ G u, with D ≠ 0 in both
  const StateSpace G = test::random_stable_system(4, 2, 3, 5, 0.3),
                   Hs = test::random_stable_system(3, 3, 2, 6, 0.3);
  for (auto sign : {FeedbackSign::kNegative, FeedbackSign::kPositive}) {
    const double s = static_cast<double>(static_cast<int>(sign));
    const auto hg = H(G), hh = H(Hs), hc = H(feedback(G, Hs, sign));
    std::vector<ComplexMatrix> ref;
    for (std::size_t k = 0; k < hg.size(); ++k)
      ref.push_back((ComplexMatrix::Identity(3, 3) - s * hg[k] * hh[k]).lu().solve(hg[k]));
    EXPECT_LT(test::relative_response_difference(hc, ref), kTol);
  }
}

TEST(Feedback, IllPosedIsRefused) {
  // D_G = 1, D_H = 1 with positive feedback: I − D_G D_H = 0
  const StateSpace one = StateSpace::gain(Matrix::Ones(1, 1));
  try {
    feedback(one, one, FeedbackSign::kPositive);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("not well-posed"), std::string::npos);
  }
}

TEST(AppendAndStack, BlocksAreWhereTheyShouldBe) {
  const StateSpace G1 = test::random_stable_system(2, 1, 2, 7),
                   G2 = test::random_stable_system(3, 2, 1, 8);
  const auto h1 = H(G1), h2 = H(G2), ha = H(append(G1, G2));
  for (std::size_t k = 0; k < h1.size(); ++k) {
    EXPECT_LT((ha[k].block(0, 0, 2, 1) - h1[k]).norm(), kTol * h1[k].norm());
    EXPECT_LT((ha[k].block(2, 1, 1, 2) - h2[k]).norm(), kTol * h2[k].norm());
    EXPECT_EQ(ha[k].block(0, 1, 2, 2).norm(), 0.0);
    EXPECT_EQ(ha[k].block(2, 0, 1, 1).norm(), 0.0);
  }
  const StateSpace G3 = test::random_stable_system(2, 1, 3, 9);
  const auto hv = H(stack_outputs(G1, G3)), h3 = H(G3);
  const auto hh = H(stack_inputs(G2, test::random_stable_system(1, 3, 1, 10)));
  EXPECT_EQ(hv[0].rows(), 5);
  EXPECT_LT((hv[4].bottomRows(3) - h3[4]).norm(), kTol * h3[4].norm());
  EXPECT_EQ(hh[0].cols(), 5);
  EXPECT_LT((hh[4].leftCols(2) - h2[4]).norm(), kTol * h2[4].norm());
  EXPECT_THROW(stack_outputs(G1, G2), InvalidInput);
  EXPECT_THROW(stack_inputs(G1, G2), InvalidInput);
}

TEST(Interconnect, DifferentTimeDomainsAreRefused) {
  const StateSpace c = StateSpace::gain(Matrix::Ones(1, 1));
  const StateSpace d = StateSpace::gain(Matrix::Ones(1, 1), 0.1);
  EXPECT_THROW(series(c, d), InvalidInput);
  EXPECT_THROW(parallel(c, d), InvalidInput);
  EXPECT_THROW(feedback(c, d), InvalidInput);
  EXPECT_THROW(append(c, d), InvalidInput);
  EXPECT_THROW(lft(c, d, 1, 1), InvalidInput);
}

// The closed loop built by hand: the plant's and the controller's equations solved together
// (Zhou–Doyle–Glover 1996 eq. 10.2 written on frequency-response matrices):
//   F_l = P11 + P12 K (I − P22 K)⁻¹ P21 at each frequency (PAPER.md eq. 13)
TEST(Lft, MatchesEquation13WithD22NonZero) {
  const int nw = 2, nu = 2, nz = 3, ny = 2;
  const StateSpace P = test::random_stable_system(6, nw + nu, nz + ny, 11, 0.5);
  const StateSpace K = test::random_stable_system(4, ny, nu, 12, 0.5);
  ASSERT_GT(P.D().bottomRightCorner(ny, nu).norm(), 0.1);  // D22 ≠ 0 really
  const StateSpace F = lft(P, K, ny, nu);
  EXPECT_EQ(F.nx(), 10);
  EXPECT_EQ(F.nu(), nw);
  EXPECT_EQ(F.ny(), nz);
  const auto hp = H(P), hk = H(K), hf = H(F);
  std::vector<ComplexMatrix> ref;
  for (std::size_t k = 0; k < hp.size(); ++k) {
    const ComplexMatrix P11 = hp[k].topLeftCorner(nz, nw), P12 = hp[k].topRightCorner(nz, nu);
    const ComplexMatrix P21 = hp[k].bottomLeftCorner(ny, nw), P22 = hp[k].bottomRightCorner(ny, nu);
    const ComplexMatrix IminusP22K = ComplexMatrix::Identity(ny, ny) - P22 * hk[k];
    ref.push_back(P11 + P12 * hk[k] * IminusP22K.lu().solve(P21));
  }
  EXPECT_LT(test::relative_response_difference(hf, ref), kTol);
}

TEST(Lft, StaticControllerOnStaticPlantByHand) {
  // P = [[d11 d12]; [d21 d22]] = [[1 2]; [3 0.5]], K = k = 0.4:
  // F_l = 1 + 2·0.4·3 / (1 − 0.5·0.4) = 1 + 2.4/0.8 = 4 (hand-worked)
  Matrix Dp(2, 2);
  Dp << 1, 2, 3, 0.5;
  const StateSpace F =
      lft(StateSpace::gain(Dp), StateSpace::gain(Matrix::Constant(1, 1, 0.4)), 1, 1);
  EXPECT_NEAR(F.D()(0, 0), 4.0, 1e-15);
}

TEST(Lft, IllPosedAndBadPartitionsAreRefused) {
  Matrix Dp(2, 2);
  Dp << 1, 2, 3, 0.5;
  // D22·DK = 0.5·2 = 1: I − D22 DK = 0
  try {
    lft(StateSpace::gain(Dp), StateSpace::gain(Matrix::Constant(1, 1, 2.0)), 1, 1);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("I - D22*DK"), std::string::npos);
  }
  EXPECT_THROW(lft(StateSpace::gain(Dp), StateSpace::gain(Matrix::Ones(1, 1)), 3, 1), InvalidInput);
  EXPECT_THROW(lft(StateSpace::gain(Dp), StateSpace::gain(Matrix::Ones(2, 1)), 1, 1), InvalidInput);
}

TEST(Lft, StabilisingStateFeedbackGivesAStableLoop) {
  // P: ẋ = x + u + w, z = x, y = x (unstable plant); K = −3: closed loop ẋ = −2x + w (analytic)
  const Matrix one = Matrix::Ones(1, 1);
  Matrix B(1, 2), C(2, 1);
  B << 1, 1;
  C << 1, 1;
  const StateSpace P(one, B, C, Matrix::Zero(2, 2));
  const StateSpace F = lft(P, StateSpace::gain(-3 * one), 1, 1);
  EXPECT_NEAR(F.A()(0, 0), -2.0, 1e-15);
  EXPECT_TRUE(is_stable(F));
  EXPECT_FALSE(is_stable(P));
}

TEST(Select, PicksEntries) {
  const StateSpace G = test::random_stable_system(3, 3, 2, 13);
  const StateSpace S = select(G, {1}, {2, 0});
  const auto hg = H(G), hs = H(S);
  EXPECT_LT(std::abs(hs[3](0, 0) - hg[3](1, 2)), kTol * std::abs(hg[3](1, 2)));
  EXPECT_LT(std::abs(hs[3](0, 1) - hg[3](1, 0)), kTol * std::abs(hg[3](1, 0)));
  EXPECT_THROW(select(G, {2}, {0}), InvalidInput);
}

}  // namespace
}  // namespace maglev::lti
