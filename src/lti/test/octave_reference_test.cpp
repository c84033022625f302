// Known answers from Octave's control package (Octave 7.3.0, control 3.4.0): c2d, freqresp and
// lsim on systems up to 20 states, MIMO, badly scaled and stiff. The files and the script that
// wrote them are in tests/data/lti/octave (generate.m; each file names the Octave call).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "core/json_io.h"
#include "lti/discretize.h"
#include "lti/frequency_response.h"
#include "lti/simulate.h"
#include "lti/system_json.h"
#include "lti/transfer_function.h"

namespace maglev::lti {
namespace {

// The goal: agree with Octave's control package to 1e-8 relative on systems up to 20 states.
constexpr double kOctaveTol = 1e-8;

std::string data(const std::string& name) {
  return std::string(MAGLEV_TEST_DATA) + "/lti/octave/" + name;
}

// max over ω of ‖H1(ω) − H2(ω)‖_max / ‖H2(ω)‖_max: relative at every frequency, so that a
// mismatch where the gain is small is not hidden by the peak
double pointwise_relative_difference(const std::vector<ComplexMatrix>& H1,
                                     const std::vector<ComplexMatrix>& H2) {
  double worst = 0.0;
  for (std::size_t k = 0; k < H1.size(); ++k)
    worst = std::max(worst, (H1[k] - H2[k]).cwiseAbs().maxCoeff() /
                                std::max(H2[k].cwiseAbs().maxCoeff(), 1e-300));
  return worst;
}

class OctaveC2d : public ::testing::TestWithParam<std::string> {};

TEST_P(OctaveC2d, MatchesAsTransferFunction) {
  const Json j = read_json_file(data(GetParam() + ".c2d.json"));
  const StateSpace sys = system_from_json(j["system"], "system");
  const double Ts = j["Ts"].get<double>();
  // frequencies from 1e-3/Ts to just below Nyquist
  const Vector w = log_frequency_grid(1e-3 / Ts, 0.999 * std::numbers::pi / Ts, 60);
  for (const Json& r : j["results"]) {
    const std::string method = r["method"].get<std::string>();
    const double prewarp = r["prewarp"].get<double>();
    const StateSpace expected = system_from_json(r["system"], "expected");
    const StateSpace ours = c2d(sys, Ts, discretization_method_from_string(method), prewarp);
    EXPECT_EQ(ours.Ts(), expected.Ts());
    const double diff =
        pointwise_relative_difference(frequency_response(ours, w), frequency_response(expected, w));
    EXPECT_LT(diff, kOctaveTol) << GetParam() << " " << method << " prewarp " << prewarp;
    // A_d is unique for every method (e^{AT}, or the Cayley transform for tustin)
    EXPECT_LT((ours.A() - expected.A()).norm(), kOctaveTol * expected.A().norm())
        << GetParam() << " " << method;
  }
}

INSTANTIATE_TEST_SUITE_P(Octave, OctaveC2d,
                         ::testing::Values("siso2", "mimo5", "mimo20", "badly_scaled6", "stiff4"));

TEST(OctaveC2dTf, Siso2CoefficientsAsOctavePrintsThem) {
  // octave-cli --eval 'pkg load control; s = ss([-1 2; 0 -3], [1; 0], [1 0], 0);
  //   [n, d] = tfdata(tf(c2d(s, 0.1, m)), "v")'   (m = zoh, foh, tustin; and 'prewarp', 5)
  // (the mode −3 is uncontrollable: G = 1/(s + 1))
  struct Case {
    DiscretizationMethod m;
    double w0;
    std::vector<double> num, den;
  };
  const std::vector<Case> cases = {
      {DiscretizationMethod::kZoh, 0, {0.095162581964040413}, {1, -0.90483741803595963}},
      {DiscretizationMethod::kFoh,
       0,
       {0.048374180359595731, 0.046788401604444675},
       {1, -0.90483741803595963}},
      {DiscretizationMethod::kTustin,
       0,
       {0.047619047619047616, 0.047619047619047637},
       {1, -0.90476190476190466}},
      {DiscretizationMethod::kTustin,
       5,
       {0.04858711860211555, 0.04858711860211555},
       {1, -0.90282576279576898}},
  };
  Matrix A(2, 2), B(2, 1), C(1, 2);
  A << -1, 2, 0, -3;
  B << 1, 0;
  C << 1, 0;
  const StateSpace sys(A, B, C, Matrix::Zero(1, 1));
  for (const Case& c : cases) {
    const TransferFunction tf = to_transfer_function(c2d(sys, 0.1, c.m, c.w0));
    const Polynomial num = trim_polynomial(tf.num(0, 0)), den = tf.den(0, 0);
    ASSERT_EQ(den.size(), 2) << to_string(c.m);
    // a numerator of lower degree than ours is one with a zero leading coefficient
    Polynomial expected_num = Polynomial::Zero(2);
    for (std::size_t k = 0; k < c.num.size(); ++k)
      expected_num(static_cast<Eigen::Index>(2 - c.num.size() + k)) = c.num[k];
    Polynomial full_num = Polynomial::Zero(2);
    full_num.tail(num.size()) = num;
    for (Eigen::Index k = 0; k < 2; ++k) {
      EXPECT_NEAR(den(k), c.den[static_cast<std::size_t>(k)], kOctaveTol) << to_string(c.m);
      EXPECT_NEAR(full_num(k), expected_num(k), kOctaveTol * 0.1) << to_string(c.m);
    }
  }
}

class OctaveFreqresp : public ::testing::TestWithParam<std::string> {};

TEST_P(OctaveFreqresp, Matches) {
  const Json j = read_json_file(data(GetParam() + ".freqresp.json"));
  const StateSpace sys = system_from_json(j["system"], "system");
  const Vector w = vector_from_json(j["w"], "w");
  std::vector<ComplexMatrix> expected;
  for (std::size_t k = 0; k < j["H_re"].size(); ++k) {
    const Matrix re = matrix_from_json(j["H_re"][k], "H_re"),
                 im = matrix_from_json(j["H_im"][k], "H_im");
    ComplexMatrix H(re.rows(), re.cols());
    H.real() = re;
    H.imag() = im;
    expected.push_back(H);
  }
  EXPECT_LT(pointwise_relative_difference(frequency_response(sys, w), expected), kOctaveTol)
      << GetParam();
}

INSTANTIATE_TEST_SUITE_P(Octave, OctaveFreqresp,
                         ::testing::Values("mimo20", "badly_scaled6", "stiff4", "mimo5_discrete"));

class OctaveLsim : public ::testing::TestWithParam<std::string> {};

TEST_P(OctaveLsim, Matches) {
  const Json j = read_json_file(data(GetParam() + ".lsim.json"));
  const StateSpace sys = system_from_json(j["system"], "system");
  const Vector t = vector_from_json(j["t"], "t"), x0 = vector_from_json(j["x0"], "x0");
  const Matrix U = matrix_from_json(j["u"], "u");
  for (const char* key : {"y_zoh", "y_foh"}) {
    if (!j.contains(key)) continue;
    const Matrix expected = matrix_from_json(j[key], key);
    const InputHold hold = std::string(key) == "y_foh" ? InputHold::kFoh : InputHold::kZoh;
    const SimulationResult r = lsim(sys, t, U, x0, hold);
    ASSERT_EQ(r.y.rows(), expected.rows());
    ASSERT_EQ(r.y.cols(), expected.cols());
    // relative to the size of each output's trajectory
    for (Eigen::Index i = 0; i < expected.cols(); ++i) {
      const double size = expected.col(i).cwiseAbs().maxCoeff();
      EXPECT_LT((r.y.col(i) - expected.col(i)).cwiseAbs().maxCoeff(), kOctaveTol * size)
          << GetParam() << " " << key << " output " << i;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Octave, OctaveLsim,
                         ::testing::Values("mimo20", "siso2", "mimo5_discrete"));

}  // namespace
}  // namespace maglev::lti
