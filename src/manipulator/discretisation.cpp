#include "manipulator/discretisation.h"

#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "core/checks.h"
#include "core/errors.h"

namespace maglev::manipulator {

lti::StateSpace tf_to_ss(const TransferFunction& tf) {
  const Polynomial den = poly_trim(tf.den);
  const Polynomial num = poly_trim(tf.num);
  demand(den[0] != 0.0, "tf_to_ss", "the denominator is zero");
  demand(num.size() <= den.size(), "tf_to_ss", "the transfer function is improper");
  const Eigen::Index n = static_cast<Eigen::Index>(den.size()) - 1;
  // Monic denominator; numerator padded to n + 1 coefficients.
  Vector a(n + 1), b = Vector::Zero(n + 1);
  for (Eigen::Index i = 0; i <= n; ++i) a(i) = den[static_cast<std::size_t>(i)] / den[0];
  for (std::size_t i = 0; i < num.size(); ++i)
    b(n + 1 - static_cast<Eigen::Index>(num.size()) + static_cast<Eigen::Index>(i)) =
        num[i] / den[0];
  const double d = b(0);
  Matrix A = Matrix::Zero(n, n), B = Matrix::Zero(n, 1), C(1, n), D(1, 1);
  // ẋ1 = −a1 x1 − … − an xn + u, ẋ_{i+1} = x_i; y = Σ (b_i − b0 a_i) x_i + b0 u.
  for (Eigen::Index j = 0; j < n; ++j) {
    A(0, j) = -a(j + 1);
    C(0, j) = b(j + 1) - d * a(j + 1);
  }
  for (Eigen::Index i = 1; i < n; ++i) A(i, i - 1) = 1.0;
  if (n > 0) B(0, 0) = 1.0;
  D(0, 0) = d;
  return lti::StateSpace(A, B, C, D);
}

lti::StateSpace c2d_tustin(const lti::StateSpace& sys, double Ts, double prewarp_rad_s) {
  demand(!sys.is_discrete(), "c2d_tustin", "the system is already discrete");
  demand(std::isfinite(Ts) && Ts > 0.0, "c2d_tustin", "Ts must be positive");
  demand(std::isfinite(prewarp_rad_s) && prewarp_rad_s >= 0.0 && prewarp_rad_s < M_PI / Ts,
         "c2d_tustin", "the prewarp frequency must be in [0, pi/Ts)");
  const double alpha =
      prewarp_rad_s > 0.0 ? prewarp_rad_s / std::tan(prewarp_rad_s * Ts / 2.0) : 2.0 / Ts;
  const Eigen::Index n = sys.nx();
  if (n == 0) return lti::StateSpace::gain(sys.D(), Ts);
  const Matrix I = Matrix::Identity(n, n);
  const Eigen::PartialPivLU<Matrix> lu(I - sys.A() / alpha);
  demand(std::abs(lu.determinant()) > 0.0 && std::isfinite(lu.determinant()), "c2d_tustin",
         "I - A/alpha is singular (a pole at s = alpha)");
  const Matrix M = lu.inverse();
  const double r = std::sqrt(2.0 / alpha);
  return lti::StateSpace(M * (I + sys.A() / alpha), r * M * sys.B(), r * sys.C() * M,
                         sys.D() + sys.C() * M * sys.B() / alpha, Ts);
}

lti::StateSpace c2d_zoh(const lti::StateSpace& sys, double Ts) {
  demand(!sys.is_discrete(), "c2d_zoh", "the system is already discrete");
  demand(std::isfinite(Ts) && Ts > 0.0, "c2d_zoh", "Ts must be positive");
  const Eigen::Index n = sys.nx(), m = sys.nu();
  if (n == 0) return lti::StateSpace::gain(sys.D(), Ts);
  Matrix aug = Matrix::Zero(n + m, n + m);
  aug.topLeftCorner(n, n) = sys.A() * Ts;
  aug.topRightCorner(n, m) = sys.B() * Ts;
  const Matrix e = aug.exp();
  return lti::StateSpace(e.topLeftCorner(n, n), e.topRightCorner(n, m), sys.C(), sys.D(), Ts);
}

lti::StateSpace discretise(const lti::StateSpace& sys, double Ts, Discretisation method,
                           double prewarp_rad_s) {
  switch (method) {
    case Discretisation::kTustin:
      return c2d_tustin(sys, Ts, prewarp_rad_s);
    case Discretisation::kTustinNoPrewarp:
      return c2d_tustin(sys, Ts, 0.0);
    case Discretisation::kZoh:
      return c2d_zoh(sys, Ts);
  }
  throw InvalidInput("discretise: unknown method");
}

std::complex<double> frequency_response(const lti::StateSpace& sys, double omega) {
  const std::complex<double> s = sys.is_discrete()
                                     ? std::exp(std::complex<double>(0.0, omega * sys.Ts()))
                                     : std::complex<double>(0.0, omega);
  const Eigen::Index n = sys.nx();
  std::complex<double> g = sys.D()(0, 0);
  if (n == 0) return g;
  const ComplexMatrix M = s * ComplexMatrix::Identity(n, n) - sys.A().cast<Complex>();
  const ComplexVector x = M.partialPivLu().solve(sys.B().col(0).cast<Complex>());
  return g + (sys.C().row(0).cast<Complex>() * x)(0);
}

std::complex<double> frequency_response(const TransferFunction& tf, double omega) {
  const std::complex<double> s(0.0, omega);
  return poly_eval(tf.num, s) / poly_eval(tf.den, s);
}

}  // namespace maglev::manipulator
