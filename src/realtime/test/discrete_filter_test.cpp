// DiscreteFilter (realtime/discrete_filter.h) against a direct recurrence on the same system, in
// long double (the oracle), on PAPER eq. 16's K_x discretized at 10 kHz: a badly scaled
// companion form (coefficients 1e2…5e10), the case the change of coordinates is for.
#include "realtime/discrete_filter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <unsupported/Eigen/KroneckerProduct>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

#include "core/errors.h"
#include "lti/discretize.h"
#include "lti/simulate.h"
#include "lti/transfer_function.h"

namespace maglev::rt {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

/// Exact ZOH (Van Loan): exp([A B; 0 0]·h) = [Ad Bd; 0 I].
lti::StateSpace zoh(const lti::StateSpace& c, double h) {
  const Eigen::Index n = c.nx(), m = c.nu();
  Matrix aug = Matrix::Zero(n + m, n + m);
  aug.topLeftCorner(n, n) = c.A();
  aug.topRightCorner(n, m) = c.B();
  const Matrix e = (aug * h).exp();
  return lti::StateSpace(e.topLeftCorner(n, n), e.topRightCorner(n, m), c.C(), c.D(), h);
}

/// PAPER eq. 16, K_x(s) = (100s³ + 50e3 s² + 10e6 s + 50e9) /
///                        (s⁴ + 81e2 s³ + 20e5 s² + 21e7 s + 21e9), controllable canonical form.
lti::StateSpace kx_continuous() {
  Matrix a = Matrix::Zero(4, 4);
  a(0, 1) = a(1, 2) = a(2, 3) = 1.0;
  a.row(3) << -21e9, -21e7, -20e5, -81e2;
  Matrix b = Matrix::Zero(4, 1);
  b(3, 0) = 1.0;
  Matrix c(1, 4);
  c << 50e9, 10e6, 50e3, 100;
  return lti::StateSpace(a, b, c, Matrix::Zero(1, 1));
}

/// y[k] of x[k+1] = A x + B u, y = C x + D u in long double, from x[0] = 0.
std::vector<std::vector<long double>> oracle(const lti::StateSpace& s,
                                             const std::vector<std::vector<double>>& u) {
  using LMat = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
  using LVec = Eigen::Matrix<long double, Eigen::Dynamic, 1>;
  const LMat a = s.A().cast<long double>(), b = s.B().cast<long double>(),
             c = s.C().cast<long double>(), d = s.D().cast<long double>();
  LVec x = LVec::Zero(s.nx());
  std::vector<std::vector<long double>> y;
  for (const auto& uk : u) {
    LVec uv(static_cast<Eigen::Index>(uk.size()));
    for (std::size_t j = 0; j < uk.size(); ++j) uv(static_cast<Eigen::Index>(j)) = uk[j];
    const LVec yk = c * x + d * uv;
    x = a * x + b * uv;
    y.emplace_back(yk.data(), yk.data() + yk.size());
  }
  return y;
}

std::vector<std::vector<double>> random_input(std::size_t steps, std::size_t m, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> dist(-1.0, 1.0);
  std::vector<std::vector<double>> u(steps, std::vector<double>(m));
  for (auto& uk : u)
    for (auto& v : uk) v = dist(gen);
  return u;
}

/// max_k |y_filter[k] − y_oracle[k]| / max_k |y_oracle[k]|
double relative_deviation_siso(DiscreteFilter& f, const lti::StateSpace& s,
                               const std::vector<std::vector<double>>& u) {
  const auto ref = oracle(s, u);
  long double worst = 0, scale = 0;
  for (std::size_t k = 0; k < u.size(); ++k) {
    const double y = f.step(u[k][0]);
    worst = std::max(worst, std::fabs(static_cast<long double>(y) - ref[k][0]));
    scale = std::max(scale, std::fabs(ref[k][0]));
  }
  return static_cast<double>(worst / scale);
}

TEST(DiscreteFilter, Eq16ControllerMatchesTheLongDoubleRecurrenceInEveryRealisation) {
  const lti::StateSpace kd = zoh(kx_continuous(), 1e-4);
  const auto u = random_input(5000, 1, 42);
  // Rounding in the double recurrence: ~n·ε per step relative to the state, accumulated over
  // the slow poles' memory (|z| ≈ 0.998, ~500 steps), plus κ(T)·ε from the change of
  // coordinates. Measured: 2.7e-15 as given and scaled, 3.3e-14 balanced; 1e-12 leaves a margin
  // of 30 over the worst.
  constexpr double kRecurrenceTol = 1e-12;
  for (Realisation r : {Realisation::kAsGiven, Realisation::kScaled, Realisation::kBalanced}) {
    DiscreteFilter f;
    f.configure(kd, {r, false});
    ASSERT_TRUE(f.is_siso());
    EXPECT_EQ(f.nx(), 4u);
    EXPECT_LT(relative_deviation_siso(f, kd, u), kRecurrenceTol)
        << "realisation " << static_cast<int>(r);
  }
}

TEST(DiscreteFilter, MatchesLtiLsimOnEq16DiscretizedByTustin) {
  // The same controller built from its transfer function by lti (tf → ss, c2d tustin prewarped
  // at 100 rad/s as a design would) and simulated by lti::lsim: the runner must reproduce
  // lsim's output. Both run the same recurrence in double on the same matrices; the balanced
  // runner differs by its change of coordinates (measured 3e-14 above on the ZOH form).
  Vector num(4), den(5);
  num << 100, 50e3, 10e6, 50e9;
  den << 1, 81e2, 20e5, 21e7, 21e9;
  const double h = 1e-4;
  const lti::StateSpace kd = lti::c2d(lti::to_state_space(lti::TransferFunction::siso(num, den)), h,
                                      lti::DiscretizationMethod::kTustin, 100.0);
  const auto u = random_input(3000, 1, 11);
  Vector t(3000);
  Matrix um(3000, 1);
  for (Eigen::Index k = 0; k < 3000; ++k) {
    t(k) = static_cast<double>(k) * h;
    um(k, 0) = u[static_cast<std::size_t>(k)][0];
  }
  const lti::SimulationResult ref = lti::lsim(kd, t, um);
  constexpr double kLsimTol = 1e-12;  // relative to max |y|, as kRecurrenceTol
  const double scale = ref.y.cwiseAbs().maxCoeff();
  for (Realisation r : {Realisation::kAsGiven, Realisation::kScaled, Realisation::kBalanced}) {
    DiscreteFilter f;
    f.configure(kd, {r, false});
    double worst = 0.0;
    for (Eigen::Index k = 0; k < 3000; ++k)
      worst = std::max(worst, std::fabs(f.step(um(k, 0)) - ref.y(k, 0)));
    EXPECT_LT(worst, kLsimTol * scale) << "realisation " << static_cast<int>(r);
  }
}

TEST(DiscreteFilter, SteadyStateIsTheDcGainOfEq16) {
  // ZOH keeps the DC gain: K_x(0) = 50e9/21e9 = 2.380952380952381. The discretized matrices
  // themselves (Eigen's exp of a companion form with entries up to 2.1e10) carry a relative
  // error of 1.9e-8 in the DC gain (measured), hence kZohTol. Against the DC gain of the
  // computed discrete system, C (I − A)⁻¹ B in long double, the realisations agree to within
  // what we measure (0 as given and scaled, 5e-15 balanced; the worst-case bound κ(I − A)·ε is
  // 5e-5 as given, κ = 2.5e11, but 1.5e-13 scaled and 1.3e-14 balanced, κ = 668 and 59).
  constexpr double kZohTol = 1e-7;
  constexpr double kDcTol = 1e-9;
  const lti::StateSpace kd = zoh(kx_continuous(), 1e-4);
  using LMat = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
  const LMat ia = LMat::Identity(4, 4) - kd.A().cast<long double>();
  const long double dc_ld =
      (kd.C().cast<long double>() * ia.fullPivLu().solve(kd.B().cast<long double>()))(0, 0);
  const double dc = static_cast<double>(dc_ld);
  EXPECT_NEAR(dc, 50.0 / 21.0, kZohTol * 50.0 / 21.0);
  for (Realisation r : {Realisation::kAsGiven, Realisation::kScaled, Realisation::kBalanced}) {
    DiscreteFilter f;
    f.configure(kd, {r, false});
    EXPECT_NEAR(f.steady_state_output(1.0), dc, kDcTol * dc)
        << "realisation " << static_cast<int>(r);
    // bumpless start: from the steady state for u = 0.5 the output stays put
    ASSERT_TRUE(f.initialise_steady_state(0.5));
    for (int k = 0; k < 1000; ++k) {
      const double y = f.step(0.5);
      ASSERT_NEAR(y, 0.5 * dc, kDcTol * dc)
          << "k = " << k << ", realisation " << static_cast<int>(r);
    }
  }
}

TEST(DiscreteFilter, ScalingKeepsTheMarkovParametersAndImprovesBalance) {
  const lti::StateSpace kd = zoh(kx_continuous(), 1e-4);
  DiscreteFilter f;
  f.configure(kd, {Realisation::kScaled, false});
  const lti::StateSpace s = f.realisation();
  // Markov parameters C A^k B are invariant under T = diag(2^k): exact up to the rounding of the
  // products (powers of 2 scale without rounding, so only the products' own rounding remains).
  Matrix ak = Matrix::Identity(4, 4), sk = Matrix::Identity(4, 4);
  for (int k = 0; k < 20; ++k) {
    const double h0 = (kd.C() * ak * kd.B())(0, 0);
    const double h1 = (s.C() * sk * s.B())(0, 0);
    EXPECT_NEAR(h1, h0, 64 * kEps * std::fabs(h0) + 1e-300) << "k = " << k;
    ak = ak * kd.A();
    sk = sk * s.A();
  }
  // The scaled matrices spread less: the largest/smallest nonzero |entry| ratio of [A B; C 0]
  // shrinks (as given it is ~1e15 for this companion form).
  auto spread = [](const lti::StateSpace& x) {
    double lo = std::numeric_limits<double>::infinity(), hi = 0;
    for (const Matrix* m : {&x.A(), &x.B(), &x.C()})
      for (Eigen::Index i = 0; i < m->size(); ++i) {
        const double v = std::fabs(m->data()[i]);
        if (v > 0) lo = std::min(lo, v), hi = std::max(hi, v);
      }
    return hi / lo;
  };
  EXPECT_LT(spread(s), spread(kd));
  // and the steady-state solve (I − A)⁻¹B is well conditioned after scaling: κ(I − A) is 2.5e11
  // as given and 668 scaled (measured with this SVD)
  auto kappa = [](const Matrix& a) {
    Eigen::JacobiSVD<Matrix> svd(Matrix::Identity(a.rows(), a.cols()) - a);
    return svd.singularValues()(0) / svd.singularValues()(a.rows() - 1);
  };
  EXPECT_GT(kappa(kd.A()), 1e10);
  EXPECT_LT(kappa(s.A()), 1e4);
}

TEST(DiscreteFilter, BalancedRealisationHasEqualDiagonalGramians) {
  const lti::StateSpace kd = zoh(kx_continuous(), 1e-4);
  DiscreteFilter f;
  f.configure(kd, {Realisation::kBalanced, false});
  const lti::StateSpace s = f.realisation();
  // Independent Gramians by the Kronecker form (I − A⊗A) vec(P) = vec(B Bᵀ).
  const Eigen::Index n = s.nx();
  const Matrix i_n2 = Matrix::Identity(n * n, n * n);
  const Matrix bb = s.B() * s.B().transpose();
  const Matrix cc = s.C().transpose() * s.C();
  const Vector p_vec = (i_n2 - Eigen::kroneckerProduct(s.A(), s.A()).eval())
                           .fullPivLu()
                           .solve(Eigen::Map<const Vector>(bb.data(), n * n));
  const Vector q_vec = (i_n2 - Eigen::kroneckerProduct(s.A().transpose(), s.A().transpose()).eval())
                           .fullPivLu()
                           .solve(Eigen::Map<const Vector>(cc.data(), n * n));
  const Matrix p = Eigen::Map<const Matrix>(p_vec.data(), n, n);
  const Matrix q = Eigen::Map<const Matrix>(q_vec.data(), n, n);
  // The Kronecker solve's error is ~κ(I − A⊗A)·ε; with |z| ≈ 0.998 poles κ ~ 1e3–1e4.
  constexpr double kGramianTol = 1e-9;
  EXPECT_LT((p - q).norm(), kGramianTol * p.norm());
  const Matrix off = p - Matrix(p.diagonal().asDiagonal());
  EXPECT_LT(off.norm(), kGramianTol * p.norm());
  // Hankel singular values in decreasing order on the diagonal
  for (Eigen::Index i = 1; i < n; ++i) EXPECT_GE(p(i - 1, i - 1), p(i, i));
}

TEST(DiscreteFilter, BalancingRefusesUnstableAndNonMinimalSystems) {
  Matrix a(2, 2), b(2, 1), c(1, 2), d = Matrix::Zero(1, 1);
  a << 1.1, 0, 0, 0.5;
  b << 1, 1;
  c << 1, 1;
  DiscreteFilter f;
  EXPECT_THROW(f.configure(lti::StateSpace(a, b, c, d, 0.01), {Realisation::kBalanced, false}),
               InvalidInput);
  a << 0.9, 0, 0, 0.5;
  b << 1, 0;  // second state uncontrollable
  EXPECT_THROW(f.configure(lti::StateSpace(a, b, c, d, 0.01), {Realisation::kBalanced, false}),
               InvalidInput);
  // as given, the same system runs
  EXPECT_NO_THROW(f.configure(lti::StateSpace(a, b, c, d, 0.01), {Realisation::kAsGiven, false}));
}

TEST(DiscreteFilter, ContinuousSystemIsRejected) {
  DiscreteFilter f;
  EXPECT_THROW(f.configure(kx_continuous()), InvalidInput);
}

TEST(DiscreteFilter, MimoMatchesTheRecurrence) {
  // A random stable 3-state, 2-input, 2-output system with a feedthrough.
  std::mt19937 gen(7);
  std::normal_distribution<double> nd;
  Matrix a(3, 3), b(3, 2), c(2, 3), d(2, 2);
  for (Matrix* m : {&a, &b, &c, &d})
    for (Eigen::Index i = 0; i < m->size(); ++i) m->data()[i] = nd(gen);
  a *= 0.9 / a.eigenvalues().cwiseAbs().maxCoeff();  // spectral radius 0.9
  const lti::StateSpace s(a, b, c, d, 1e-3);
  const auto u = random_input(500, 2, 3);
  const auto ref = oracle(s, u);
  // ~n·ε per step, forgotten at rate 0.9: a few hundred ε relative to the output's size.
  constexpr double kMimoTol = 1e-12;
  for (Realisation r : {Realisation::kAsGiven, Realisation::kScaled, Realisation::kBalanced}) {
    DiscreteFilter f;
    f.configure(s, {r, false});
    EXPECT_FALSE(f.is_siso());
    double yk[2];
    for (std::size_t k = 0; k < u.size(); ++k) {
      f.step(u[k], yk);
      for (int i = 0; i < 2; ++i)
        ASSERT_NEAR(yk[i], static_cast<double>(ref[k][static_cast<std::size_t>(i)]), kMimoTol * 10)
            << "k = " << k << ", realisation " << static_cast<int>(r);
    }
  }
}

TEST(DiscreteFilter, OneSampleDelayOutputsThePreviousResult) {
  const lti::StateSpace kd = zoh(kx_continuous(), 1e-4);
  DiscreteFilter direct, delayed;
  direct.configure(kd, {Realisation::kScaled, false});
  delayed.configure(kd, {Realisation::kScaled, true});
  const auto u = random_input(200, 1, 5);
  double previous = 0.0;  // y[−1] = 0
  for (const auto& uk : u) {
    const double y = direct.step(uk[0]);
    EXPECT_EQ(delayed.step(uk[0]), previous);
    previous = y;
  }
  // MIMO path too
  DiscreteFilter md;
  md.configure(kd, {Realisation::kScaled, true});
  direct.reset();
  previous = 0.0;
  for (const auto& uk : u) {
    double y = 0.0;
    md.step(uk, std::span<double>(&y, 1));
    EXPECT_EQ(y, previous);
    previous = direct.step(uk[0]);
  }
}

TEST(DiscreteFilter, NoSteadyStateWithAPoleAtOne) {
  // a discrete integrator x[k+1] = x + u: no steady state for u ≠ 0
  DiscreteFilter f;
  f.configure(lti::StateSpace(Matrix::Ones(1, 1), Matrix::Ones(1, 1), Matrix::Ones(1, 1),
                              Matrix::Zero(1, 1), 0.1),
              {Realisation::kAsGiven, false});
  EXPECT_FALSE(f.initialise_steady_state(1.0));
  EXPECT_TRUE(std::isnan(f.steady_state_output(1.0)));
  // and it integrates: y[k] = k
  for (int k = 0; k < 5; ++k) EXPECT_EQ(f.step(1.0), k);
}

TEST(DiscreteFilter, StaticGain) {
  DiscreteFilter f;
  f.configure(lti::StateSpace::gain(Matrix::Constant(1, 1, 2.5), 0.01));
  EXPECT_EQ(f.nx(), 0u);
  EXPECT_EQ(f.step(2.0), 5.0);
  EXPECT_EQ(f.steady_state_output(2.0), 5.0);
}

}  // namespace
}  // namespace maglev::rt

namespace maglev::rt {
namespace {

TEST(DiscreteFilter, CopiesAreIndependent) {
  // Controllers hold filters by value (arrays of six): a copy must own its state.
  const lti::StateSpace kd = zoh(kx_continuous(), 1e-4);
  DiscreteFilter a;
  a.configure(kd);
  a.step(1.0);
  a.step(-0.5);
  DiscreteFilter b = a;  // same state
  const double ya = a.step(0.25);
  EXPECT_EQ(b.step(0.25), ya);
  a.step(3.0);  // a moves on, b does not see it
  DiscreteFilter c = b;
  EXPECT_EQ(b.step(0.0), c.step(0.0));
  std::vector<DiscreteFilter> moved;
  moved.push_back(std::move(c));
  EXPECT_EQ(moved[0].step(1.0), b.step(1.0));
}

}  // namespace
}  // namespace maglev::rt

namespace maglev::rt {
namespace {

TEST(DiscreteFilter, UnrolledSisoStepIsBitwiseTheGenericLoopForEveryStateDimension) {
  // step(double) runs a compile-time-unrolled kernel for n ≤ kUnrolledStates and the generic
  // loop above; the span overload always runs the generic loop with the same order of summation.
  // Both must give identical doubles (not merely close) for every n, with and without the
  // output delay, so that the fast path changes no simulated result.
  std::mt19937 gen(11);
  std::normal_distribution<double> nd;
  for (std::size_t n = 0; n <= DiscreteFilter::kUnrolledStates + 2; ++n) {
    const auto ni = static_cast<Eigen::Index>(n);
    Matrix a(ni, ni), b(ni, 1), c(1, ni), d(1, 1);
    for (Matrix* m : {&a, &b, &c, &d})
      for (Eigen::Index i = 0; i < m->size(); ++i) m->data()[i] = nd(gen);
    if (n > 0) a *= 0.95 / a.eigenvalues().cwiseAbs().maxCoeff();
    const lti::StateSpace s(a, b, c, d, 1e-4);
    for (bool delay : {false, true}) {
      DiscreteFilter fast, generic;
      fast.configure(s, {Realisation::kScaled, delay});
      generic.configure(s, {Realisation::kScaled, delay});
      ASSERT_TRUE(fast.is_siso());
      const auto u = random_input(300, 1, static_cast<unsigned>(20 + n));
      for (std::size_t k = 0; k < u.size(); ++k) {
        double yg = 0.0;
        generic.step(u[k], std::span<double>(&yg, 1));
        ASSERT_EQ(fast.step(u[k][0]), yg) << "n = " << n << ", k = " << k << ", delay " << delay;
      }
    }
  }
}

}  // namespace
}  // namespace maglev::rt

namespace maglev::rt {
namespace {

TEST(SisoFilterBank, LanesEqualTheFiltersSteppedOneByOne) {
  // Six lanes of different state dimensions (the bank pads to the widest, 8) plus eq. 16's
  // badly scaled K_x: every output must equal the individual filter's (ASSERT_EQ on doubles).
  std::mt19937 gen(3);
  std::normal_distribution<double> nd;
  std::array<DiscreteFilter, 6> filters, reference;
  const std::size_t dims[5] = {1, 3, 8, 0, 5};
  for (std::size_t l = 0; l < 5; ++l) {
    const auto n = static_cast<Eigen::Index>(dims[l]);
    Matrix a(n, n), b(n, 1), c(1, n), d(1, 1);
    for (Matrix* m : {&a, &b, &c, &d})
      for (Eigen::Index i = 0; i < m->size(); ++i) m->data()[i] = nd(gen);
    if (n > 0) a *= 0.97 / a.eigenvalues().cwiseAbs().maxCoeff();
    filters[l].configure(lti::StateSpace(a, b, c, d, 1e-4));
  }
  filters[5].configure(zoh(kx_continuous(), 1e-4));
  reference = filters;
  SisoFilterBank<6> bank;
  ASSERT_TRUE(bank.configure(filters));
  EXPECT_EQ(bank.nx(), 8u);
  const auto u = random_input(2000, 6, 17);
  for (int pass = 0; pass < 2; ++pass) {  // reset() restarts both identically
    for (std::size_t k = 0; k < u.size(); ++k) {
      std::array<double, 6> uk{}, yk{};
      for (std::size_t l = 0; l < 6; ++l) uk[l] = u[k][l];
      bank.step(uk, yk);
      for (std::size_t l = 0; l < 6; ++l)
        ASSERT_EQ(yk[l], reference[l].step(uk[l])) << "lane " << l << ", k " << k;
    }
    bank.reset();
    for (auto& f : reference) f.reset();
  }
}

TEST(SisoFilterBank, RefusesWhatItCannotRun) {
  std::array<DiscreteFilter, 2> f;
  f[0].configure(zoh(kx_continuous(), 1e-4));
  f[1].configure(zoh(kx_continuous(), 1e-4), {Realisation::kScaled, true});  // output delay
  SisoFilterBank<2> bank;
  EXPECT_FALSE(bank.configure(f));
  EXPECT_FALSE(bank.configured());
  f[1].configure(lti::StateSpace(Matrix::Identity(9, 9) * 0.5, Matrix::Ones(9, 1),
                                 Matrix::Ones(1, 9), Matrix::Zero(1, 1), 1e-4));  // 9 states
  EXPECT_FALSE(bank.configure(f));
}

}  // namespace
}  // namespace maglev::rt
