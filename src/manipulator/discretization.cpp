#include "manipulator/discretization.h"

#include <cmath>

#include "core/checks.h"
#include "core/errors.h"
#include "lti/discretize.h"
#include "lti/frequency_response.h"
#include "lti/transfer_function.h"

namespace maglev::manipulator {

lti::StateSpace tf_to_ss(const TransferFunction& tf) {
  const Polynomial den = poly_trim(tf.den);
  const Polynomial num = poly_trim(tf.num);
  demand(den[0] != 0.0, "tf_to_ss", "the denominator is zero");
  demand(num.size() <= den.size(), "tf_to_ss", "the transfer function is improper");
  const auto to_vec = [](const Polynomial& p) {
    return lti::Polynomial(Eigen::Map<const Vector>(p.data(), static_cast<Eigen::Index>(p.size())));
  };
  return lti::to_state_space(lti::TransferFunction::siso(to_vec(num), to_vec(den)));
}

lti::StateSpace c2d_tustin(const lti::StateSpace& sys, double Ts, double prewarp_rad_s) {
  return lti::c2d(sys, Ts, lti::DiscretizationMethod::kTustin, prewarp_rad_s);
}

lti::StateSpace c2d_zoh(const lti::StateSpace& sys, double Ts) {
  return lti::c2d(sys, Ts, lti::DiscretizationMethod::kZoh);
}

lti::StateSpace discretize(const lti::StateSpace& sys, double Ts, Discretization method,
                           double prewarp_rad_s) {
  switch (method) {
    case Discretization::kTustin:
      return c2d_tustin(sys, Ts, prewarp_rad_s);
    case Discretization::kTustinNoPrewarp:
      return c2d_tustin(sys, Ts, 0.0);
    case Discretization::kZoh:
      return c2d_zoh(sys, Ts);
  }
  throw InvalidInput("discretize: unknown method");
}

std::complex<double> frequency_response(const lti::StateSpace& sys, double omega) {
  const Complex x =
      sys.is_discrete() ? std::exp(Complex(0.0, omega * sys.Ts())) : Complex(0.0, omega);
  return lti::evaluate(sys, x)(0, 0);
}

std::complex<double> frequency_response(const TransferFunction& tf, double omega) {
  const std::complex<double> s(0.0, omega);
  return poly_eval(tf.num, s) / poly_eval(tf.den, s);
}

}  // namespace maglev::manipulator
