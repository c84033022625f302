#pragma once
/// @file The manipulator's axis models (PAPER.md eq. 1–3), the reference model (eq. 4), the
/// model-reference law (eq. 8), the error dynamics (eq. 9) and the published controllers of
/// eq. 16 and Table 1, as data and as characteristic polynomials of the single-axis loops.
///
/// States are in sensor units (volts): with y = K_s q, eq. 2 reads ÿ + a1 ẏ + a0 y = g u with
/// g = b·K_a·K_s, so the controller works entirely in the units of its I/O (rt::Controller:
/// measurement and command in volts). A reference in SI (m, rad) is multiplied by K_s.
#include <array>
#include <complex>

#include "core/types.h"
#include "lti/state_space.h"
#include "lti/transfer_function.h"
#include "manipulator/config.h"

namespace maglev::manipulator {

/// eq. 3 in sensor units: q_p = [y; ẏ], A_p = [0 1; −a0 −a1], B_p = [0; g], output y (C = [1 0]).
lti::StateSpace axis_plant(const AxisModel& axis);

/// s² + a1 s + a0, the denominator of the axis transfer function g/(s² + a1 s + a0) (eq. 2).
lti::Polynomial axis_denominator(const AxisModel& axis);

/// The two open-loop poles of eq. 1 by the quadratic formula, s = −a1/2 ± √(a1²/4 − a0), larger
/// real part first. x at the paper's numbers: +26.3 and −19.9 rad/s.
std::array<std::complex<double>, 2> open_loop_poles(const AxisModel& axis);

/// eq. 4: A_m = [0 1; −ωn² −2ζωn], B_m = [0; ωn²]; state q_m = [position; velocity], output
/// the position (C = [1 0]), unit DC gain.
lti::StateSpace reference_model(double omega_n, double zeta);

/// eq. 8 written out for the companion forms of eq. 3 and eq. 4: since B_p = [0; g],
///   u_r = B_p⁺{(A_m − A_p) q_p + B_m r} = k_q·y + k_v·ẏ + k_r·r,
///   k_q = (a0 − ωn²)/g, k_v = (a1 − 2ζωn)/g, k_r = ωn²/g,
/// and B_p B_p⁺ (A_m − A_p) = A_m − A_p exactly (the first rows are zero), so the matching
/// condition of model-reference control holds and eq. 7 reduces to eq. 9 without residue.
struct MrcGains {
  double k_q = 0.0;  ///< V/V on the measured position
  double k_v = 0.0;  ///< V/(V/s) on the estimated velocity
  double k_r = 0.0;  ///< V/V on the reference (in sensor units)
};
MrcGains mrc_gains(const AxisModel& axis, double omega_n, double zeta);

/// eq. 8 computed literally, B_p⁺ = (B_pᵀB_p)⁻¹B_pᵀ: the 1×2 gain on q_p and the 1×1 gain on r
/// ([K_qp | K_r]); used to check mrc_gains against the equation as printed.
Matrix mrc_gain_matrix(const AxisModel& axis, double omega_n, double zeta);

/// Eq. 7 closed loop of the plant with u = u_r(q_p, r) − u_h and the reference model, states
/// [q_m; q_p], inputs [r; u_h], outputs q_e = q_m − q_p. Its error coordinates must reproduce
/// eq. 9 (q̇_e = A_m q_e + B_p u_h) exactly; tests check this.
lti::StateSpace mrc_closed_loop(const AxisModel& axis, double omega_n, double zeta);

/// eq. 9: q̇_e = A_m q_e + B_p u_h, output the position error e = q_m − q_p (C = [1 0]).
lti::StateSpace error_dynamics(const AxisModel& axis, double omega_n, double zeta);

/// eq. 16 exactly as published, for x, y, θ (rt::kX, rt::kY, rt::kTheta). The paper gives none
/// for z, ψ, φ: InvalidInput for those axes.
lti::TransferFunction published_hinf(int axis);
/// True on x, y, θ.
bool has_published_hinf(int axis);

/// The PID of Table 1 / PidAxisConfig as a transfer function with the first-order derivative
/// filter, C(s) = kp + ki/s + kd·s·ω_f/(s + ω_f) (error-driven form, set-point weights 1).
lti::TransferFunction pid_transfer_function(const PidAxisConfig& pid);

/// Which sign the H∞ part enters with (SYSTEM.md, "Sign of u_h"). u = u_r − u_h, and
///  - kAttenuating: u_h = K·(q_p − q_m) = −K·q_e: the error loop of eq. 9 is negative feedback
///    and the H∞ part attenuates the error at low frequency (|S(0)| < 1). The project's choice.
///  - kAmplifying: u_h = +K·q_e: positive feedback of the error; stable on part of the range
///    but |S(0)| > 1.
enum class HinfSign { kAttenuating, kAmplifying };

/// Characteristic polynomial of the error loop of eq. 9 closed with K = num/den:
/// (s² + 2ζωn s + ωn²)·den ± g·num (+ for the attenuating sign).
lti::Polynomial hinf_loop_polynomial(const lti::TransferFunction& k, double g, double omega_n,
                                     double zeta, HinfSign sign = HinfSign::kAttenuating);

/// Characteristic polynomial of the axis closed with the PID (negative feedback):
/// (s² + a1 s + a0)·den_C + g·num_C.
lti::Polynomial pid_loop_polynomial(const lti::TransferFunction& pid, double g, double c_m,
                                    double k_m);

/// Sensitivity of the error loop at DC, S(0) = 1/(1 ± L(0)), L = G_e K, G_e = g/(s²+2ζωn s+ωn²).
double hinf_loop_dc_sensitivity(const lti::TransferFunction& k, double g, double omega_n,
                                HinfSign sign = HinfSign::kAttenuating);

}  // namespace maglev::manipulator
