#include "realtime/pid.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "core/checks.h"

namespace maglev::rt {

namespace {
constexpr const char* kWhere = "Pid::configure";

void demand_finite_field(double v, const char* name) {
  demand(std::isfinite(v), kWhere, std::string(name) + " is not a finite number");
}
void demand_nonnegative_field(double v, const char* name) {
  demand_finite_field(v, name);
  demand(v >= 0.0, kWhere, std::string(name) + " must be >= 0");
}
}  // namespace

double tf_from_cutoff_hz(double cutoff_hz) {
  demand(std::isfinite(cutoff_hz) && cutoff_hz > 0.0, "tf_from_cutoff_hz",
         "cutoff must be a finite frequency > 0 Hz");
  return 1.0 / (2.0 * std::numbers::pi * cutoff_hz);
}

void Pid::configure(const PidConfig& config, double Ts) {
  demand(std::isfinite(Ts) && Ts > 0.0, kWhere, "Ts must be a finite sample time > 0 s");
  demand_nonnegative_field(config.kp, "kp");
  demand_nonnegative_field(config.ki, "ki");
  demand_nonnegative_field(config.kd, "kd");
  demand_finite_field(config.setpoint_weight_p, "setpoint_weight_p");
  demand_finite_field(config.setpoint_weight_d, "setpoint_weight_d");
  demand_nonnegative_field(config.derivative_filter_tf, "derivative_filter_tf");
  if (config.derivative_method == DerivativeMethod::kTustin && config.kd > 0.0)
    demand(
        config.derivative_filter_tf > 0.0, kWhere,
        "derivative_filter_tf must be > 0 with the Tustin derivative (its pole is -1 at Tf = 0)");
  demand(!std::isnan(config.u_min), kWhere, "u_min is NaN");
  demand(!std::isnan(config.u_max), kWhere, "u_max is NaN");
  demand(config.u_min < config.u_max, kWhere, "u_min must be < u_max");
  demand(config.u_min < std::numeric_limits<double>::infinity(), kWhere, "u_min is +Inf");
  demand(config.u_max > -std::numeric_limits<double>::infinity(), kWhere, "u_max is -Inf");
  demand_nonnegative_field(config.tracking_tt, "tracking_tt");
  if (config.anti_windup == AntiWindup::kBackCalculation && config.tracking_tt > 0.0)
    demand(config.tracking_tt >= Ts, kWhere,
           "tracking_tt must be >= Ts (the tracking step Ts/Tt would overshoot)");
  cfg_ = config;
  h_ = Ts;
  compute_coefficients();
  reset();
}

PidCoefficients pid_coefficients(const PidConfig& config, double h) noexcept {
  const double tf = config.derivative_filter_tf;
  PidCoefficients c;
  c.bi = config.ki * h;
  if (config.derivative_method == DerivativeMethod::kBackwardDifference) {
    // Backward difference of Tf·Ḋ + D = Kd·ė_d: (Tf/h)(D[k] − D[k−1]) + D[k] = (Kd/h)Δe_d[k].
    c.ad = tf / (tf + h);
    c.bd = config.kd / (tf + h);
  } else {
    // Tustin, s = (2/h)(z − 1)/(z + 1): (2Tf/h)(D[k] − D[k−1]) + D[k] + D[k−1] = (2Kd/h)Δe_d[k].
    c.ad = (2.0 * tf - h) / (2.0 * tf + h);
    c.bd = 2.0 * config.kd / (2.0 * tf + h);
  }
  return c;
}

void Pid::compute_coefficients() noexcept {
  const double h = h_;
  const PidCoefficients c = pid_coefficients(cfg_, h);
  bi_ = c.bi;
  ad_ = c.ad;
  bd_ = c.bd;
  // Tracking time constant, Åström–Hägglund §3.5: Tt = √(Ti·Td), Ti = Kp/Ki, Td = Kd/Kp.
  double tt = cfg_.tracking_tt;
  if (tt <= 0.0) {
    if (cfg_.ki > 0.0 && cfg_.kp > 0.0) {
      const double ti = cfg_.kp / cfg_.ki;
      const double td = cfg_.kd / cfg_.kp;
      tt = td > 0.0 ? std::sqrt(ti * td) : ti;
    } else {
      tt = h;  // no integral to wind up (Ki = 0) or pure I: track in one step
    }
    tt = std::max(tt, h);
  }
  tt_ = tt;
  ao_ = h / tt;
}

void Pid::reset() noexcept {
  i_ = 0.0;
  d_ = 0.0;
  ed_prev_ = 0.0;
  have_prev_ = false;
  v_ = 0.0;
  saturated_ = false;
  last_p_error_ = 0.0;
}

void Pid::initialise(double u0, double r, double y, double feedforward) noexcept {
  const double ep = cfg_.setpoint_weight_p * r - y;
  d_ = 0.0;
  ed_prev_ = cfg_.setpoint_weight_d * r - y;
  have_prev_ = true;
  i_ = u0 - cfg_.kp * ep - feedforward;
  v_ = u0;
  saturated_ = false;
  last_p_error_ = ep;
}

bool Pid::set_gains(double kp, double ki, double kd) noexcept {
  if (!(std::isfinite(kp) && std::isfinite(ki) && std::isfinite(kd))) return false;
  if (kp < 0.0 || ki < 0.0 || kd < 0.0) return false;
  if (cfg_.derivative_method == DerivativeMethod::kTustin && kd > 0.0 &&
      !(cfg_.derivative_filter_tf > 0.0))
    return false;
  // §3.7 "Parameter changes": keep v continuous, P_old + I_old = P_new + I_new at the last error.
  if (cfg_.bumpless_gain_change) i_ += (cfg_.kp - kp) * last_p_error_;
  // D is a filter state in output units: a change of Kd scales only future increments, so it
  // does not jump (the same holds for I, which is kept in output units, not as ∫e).
  cfg_.kp = kp;
  cfg_.ki = ki;
  cfg_.kd = kd;
  compute_coefficients();
  return true;
}

}  // namespace maglev::rt
