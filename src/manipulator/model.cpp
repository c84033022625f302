#include "manipulator/model.h"

#include <cmath>

#include "core/checks.h"
#include "core/errors.h"

namespace maglev::manipulator {

namespace {

void demand_positive_gain(const AxisModel& axis, std::string_view where) {
  demand(std::isfinite(axis.gain()) && axis.gain() > 0.0, where,
         "the axis gain g = k_f*k_a*k_s must be positive and finite");
}

void demand_reference(double omega_n, double zeta, std::string_view where) {
  demand(std::isfinite(omega_n) && omega_n > 0.0, where, "omega_n must be positive");
  demand(std::isfinite(zeta) && zeta > 0.0, where, "zeta must be positive");
}

}  // namespace

lti::StateSpace axis_plant(const AxisModel& axis) {
  demand_positive_gain(axis, "axis_plant");
  Matrix A(2, 2), B(2, 1), C(1, 2), D = Matrix::Zero(1, 1);
  A << 0.0, 1.0, -axis.k_m, -axis.c_m;
  B << 0.0, axis.gain();
  C << 1.0, 0.0;
  return lti::StateSpace(A, B, C, D);
}

lti::Polynomial axis_denominator(const AxisModel& axis) {
  return lti::Polynomial{{1.0, axis.c_m, axis.k_m}};
}

std::array<std::complex<double>, 2> open_loop_poles(const AxisModel& axis) {
  // s² + a1 s + a0 = 0 → s = −a1/2 ± √(a1²/4 − a0).
  const std::complex<double> h = -axis.c_m / 2.0;
  const std::complex<double> d =
      std::sqrt(std::complex<double>(axis.c_m * axis.c_m / 4.0 - axis.k_m));
  std::array<std::complex<double>, 2> p = {h + d, h - d};
  if (p[1].real() > p[0].real()) std::swap(p[0], p[1]);
  return p;
}

lti::StateSpace reference_model(double omega_n, double zeta) {
  demand_reference(omega_n, zeta, "reference_model");
  Matrix A(2, 2), B(2, 1), C(1, 2), D = Matrix::Zero(1, 1);
  A << 0.0, 1.0, -omega_n * omega_n, -2.0 * zeta * omega_n;
  B << 0.0, omega_n * omega_n;
  C << 1.0, 0.0;
  return lti::StateSpace(A, B, C, D);
}

MrcGains mrc_gains(const AxisModel& axis, double omega_n, double zeta) {
  demand_positive_gain(axis, "mrc_gains");
  demand_reference(omega_n, zeta, "mrc_gains");
  const double g = axis.gain();
  return {(axis.k_m - omega_n * omega_n) / g, (axis.c_m - 2.0 * zeta * omega_n) / g,
          omega_n * omega_n / g};
}

Matrix mrc_gain_matrix(const AxisModel& axis, double omega_n, double zeta) {
  const lti::StateSpace p = axis_plant(axis);
  const lti::StateSpace m = reference_model(omega_n, zeta);
  const Matrix& Bp = p.B();
  // eq. 8: B_p⁺ = (B_pᵀB_p)⁻¹B_pᵀ.
  const Matrix Bp_pinv = (Bp.transpose() * Bp).inverse() * Bp.transpose();
  Matrix K(1, 3);
  K.leftCols(2) = Bp_pinv * (m.A() - p.A());
  K.rightCols(1) = Bp_pinv * m.B();
  return K;
}

lti::StateSpace mrc_closed_loop(const AxisModel& axis, double omega_n, double zeta) {
  const lti::StateSpace p = axis_plant(axis);
  const lti::StateSpace m = reference_model(omega_n, zeta);
  const Matrix K = mrc_gain_matrix(axis, omega_n, zeta);
  // States [q_m; q_p], inputs [r; u_h]; u = u_r − u_h (eq. 5) with u_r = K_qp q_p + K_r r.
  Matrix A = Matrix::Zero(4, 4), B = Matrix::Zero(4, 2), C(2, 4), D = Matrix::Zero(2, 2);
  A.topLeftCorner(2, 2) = m.A();
  A.bottomRightCorner(2, 2) = p.A() + p.B() * K.leftCols(2);
  B.topLeftCorner(2, 1) = m.B();
  B.bottomLeftCorner(2, 1) = p.B() * K.rightCols(1);
  B.bottomRightCorner(2, 1) = -p.B();
  C << Matrix::Identity(2, 2), -Matrix::Identity(2, 2);  // q_e = q_m − q_p (eq. 6)
  return lti::StateSpace(A, B, C, D);
}

lti::StateSpace error_dynamics(const AxisModel& axis, double omega_n, double zeta) {
  const lti::StateSpace p = axis_plant(axis);
  const lti::StateSpace m = reference_model(omega_n, zeta);
  Matrix C(1, 2);
  C << 1.0, 0.0;
  return lti::StateSpace(m.A(), p.B(), C, Matrix::Zero(1, 1));
}

bool has_published_hinf(int axis) { return is_planar(axis); }

lti::TransferFunction published_hinf(int axis) {
  // eq. 16 as printed (PAPER.md): the numerator is common, the denominators differ.
  const lti::Polynomial num{{100.0, 50e3, 10e6, 50e9}};
  switch (axis) {
    case rt::kX:
      return lti::TransferFunction::siso(num, lti::Polynomial{{1.0, 81e2, 20e5, 21e7, 21e9}});
    case rt::kY:
      return lti::TransferFunction::siso(num, lti::Polynomial{{1.0, 81e2, 19e5, 20e7, 20e9}});
    case rt::kTheta:
      return lti::TransferFunction::siso(num, lti::Polynomial{{1.0, 78e2, 17e5, 15e7, 15e9}});
    default:
      throw InvalidInput("published_hinf: eq. 16 gives no controller for axis " +
                         std::string(axis_name(axis)));
  }
}

lti::TransferFunction pid_transfer_function(const PidAxisConfig& pid) {
  const double wf = 2.0 * M_PI * pid.derivative_filter_hz;
  demand(std::isfinite(wf) && wf > 0.0, "pid_transfer_function",
         "derivative_filter_hz must be positive");
  // C(s) = [kp s (s + ω_f) + ki (s + ω_f) + kd ω_f s²] / [s (s + ω_f)].
  const lti::Polynomial num{{pid.kp + pid.kd * wf, pid.kp * wf + pid.ki, pid.ki * wf}};
  const lti::Polynomial den{{1.0, wf, 0.0}};
  return lti::TransferFunction::siso(num, den);
}

lti::Polynomial hinf_loop_polynomial(const lti::TransferFunction& k, double g, double omega_n,
                                     double zeta, HinfSign sign) {
  const lti::Polynomial ge_den{{1.0, 2.0 * zeta * omega_n, omega_n * omega_n}};
  const double s = sign == HinfSign::kAttenuating ? 1.0 : -1.0;
  return lti::add_polynomials(lti::multiply_polynomials(ge_den, k.den(0, 0)),
                              k.num(0, 0) * (s * g));
}

lti::Polynomial pid_loop_polynomial(const lti::TransferFunction& pid, double g, double c_m,
                                    double k_m) {
  return lti::add_polynomials(
      lti::multiply_polynomials(lti::Polynomial{{1.0, c_m, k_m}}, pid.den(0, 0)),
      pid.num(0, 0) * g);
}

double hinf_loop_dc_sensitivity(const lti::TransferFunction& k, double g, double omega_n,
                                HinfSign sign) {
  const double k0 = k.num(0, 0).tail(1)(0) / k.den(0, 0).tail(1)(0);
  const double l0 = g / (omega_n * omega_n) * k0;
  return 1.0 / (1.0 + (sign == HinfSign::kAttenuating ? l0 : -l0));
}

}  // namespace maglev::manipulator
