#pragma once
/// @file A discrete PID controller as real-time libraries write it (ros-controls control_toolbox;
/// K. J. Åström, T. Hägglund, "Advanced PID Control", ISA 2006, ch. 3, §3.5 "Windup" and the
/// computer code of §3.7 "Digital implementation"). Used for the paper's baseline (Table 1) and
/// for the levitation axes.
///
/// Continuous law (parallel form, set-point weights b and c):
///
///     v(t) = Kp·(b·r − y) + Ki·∫(r − y) dt + D + u_ff,      u = sat(v, u_min, u_max)
///     Tf·dD/dt + D = Kd · d/dt (c·r − y)                    (derivative through a 1st-order
///     filter)
///
/// c = 0 (the default) is "derivative on measurement": a set-point step gives no derivative kick.
///
/// Discretization at the fixed sample time h = Ts (Åström–Hägglund §3.7):
///   - integral: forward Euler, I[k+1] = I[k] + Ki·h·(r[k] − y[k]) (+ anti-windup term below), so
///     the command u[k] uses I[k] and never waits on the current sample (no algebraic loop with the
///     saturation, and the integral's state is in output units: a change of Ki does not jump u);
///   - derivative filter: backward difference (default),
///         D[k] = Tf/(Tf + h) · D[k−1] + Kd/(Tf + h) · (e_d[k] − e_d[k−1]),   e_d = c·r − y,
///     stable and free of ringing for every Tf ≥ 0 (its pole Tf/(Tf+h) lies in [0, 1); Tf = 0 gives
///     the unfiltered difference Kd·Δe_d/h), which is why Åström–Hägglund recommend it; or Tustin,
///         D[k] = (2Tf − h)/(2Tf + h) · D[k−1] + 2Kd/(2Tf + h) · (e_d[k] − e_d[k−1]),
///     which matches the filter's phase better below the cut-off but whose pole becomes negative
///     for Tf < h/2 (alternating-sign ringing); Tustin therefore demands Tf > 0.
///   - anti-windup (selectable, see AntiWindup).
///
/// Bumpless operation: initialise(u0, r, y) sets the state so that the next step(r, y) returns u0
/// (Åström–Hägglund §3.6 "Mode switches"); set_gains() changes Kp, Ki, Kd between steps and, when
/// PidConfig::bumpless_gain_change is set, moves the difference Kp_old·(b·r − y) − Kp_new·(b·r − y)
/// into the integral so that the output does not jump (§3.7 "Parameter changes").
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace maglev::rt {

/// How the integral is kept from winding up while the output saturates (control_toolbox names).
enum class AntiWindup : std::uint8_t {
  kNone,             ///< I[k+1] = I[k] + Ki·h·e[k]
  kBackCalculation,  ///< I[k+1] = I[k] + Ki·h·e[k] + (h/Tt)·(u[k] − v[k])   (Å–H eq. 3.23)
  kConditionalIntegration,  ///< clamping: skip the integration while v is beyond a limit and
                            ///< e[k] would drive it further out (Å–H §3.5 "Conditional
                            ///< integration")
};

/// Discretization of the derivative filter (see the file comment for the reason of the default).
enum class DerivativeMethod : std::uint8_t { kBackwardDifference, kTustin };

/// Plain configuration: gains in output units per input unit (e.g. V/V for the machine's I/O).
struct PidConfig {
  double kp = 0.0;                 ///< proportional gain Kp
  double ki = 0.0;                 ///< integral gain Ki (per second); Ti = Kp/Ki
  double kd = 0.0;                 ///< derivative gain Kd (seconds); Td = Kd/Kp
  double setpoint_weight_p = 1.0;  ///< b in Kp·(b·r − y)
  double setpoint_weight_d = 0.0;  ///< c in d/dt(c·r − y); 0 = derivative on measurement
  /// Derivative-filter time constant Tf ≥ 0, s (cut-off ω_c = 1/Tf; see tf_from_cutoff_hz()).
  double derivative_filter_tf = 0.0;
  DerivativeMethod derivative_method = DerivativeMethod::kBackwardDifference;
  double u_min = -std::numeric_limits<double>::infinity();  ///< lower output limit
  double u_max = std::numeric_limits<double>::infinity();   ///< upper output limit
  AntiWindup anti_windup = AntiWindup::kBackCalculation;
  /// Tracking time constant Tt of back-calculation, s. 0 selects Åström–Hägglund's rule
  /// Tt = √(Ti·Td) (or Ti when Kd = 0), raised to at least h so that the tracking step h/Tt ≤ 1
  /// never overshoots. An explicit value must be ≥ h.
  double tracking_tt = 0.0;
  /// set_gains() keeps the output continuous by absorbing the change of the P term into I.
  bool bumpless_gain_change = true;
};

/// Tf for a first-order filter with cut-off frequency f_c (Hz): Tf = 1/(2π f_c).
double tf_from_cutoff_hz(double cutoff_hz);

/// The coefficients of Pid::step()'s linear difference equations at sample time h (the file
/// comment derives them; Åström–Hägglund §3.7 names):
///   I[k+1] = I[k] + bi·e[k] (+ anti-windup),   D[k] = ad·D[k−1] + bd·(e_d[k] − e_d[k−1]).
/// Unchecked: configure() validates `config` and h first.
struct PidCoefficients {
  double bi = 0.0;  ///< Ki·h
  double ad = 0.0;  ///< derivative filter pole: Tf/(Tf + h), or (2Tf − h)/(2Tf + h) with Tustin
  double bd = 0.0;  ///< derivative filter gain: Kd/(Tf + h), or 2Kd/(2Tf + h) with Tustin
};
PidCoefficients pid_coefficients(const PidConfig& config, double h) noexcept;

/// One PID loop. configure() validates and computes the coefficients; step() is noexcept and
/// allocation-free (the state is five doubles). Not thread-safe: one owner calls step().
class Pid {
 public:
  /// Validates `config` and `Ts` (> 0, finite) and resets the state to zero. Throws InvalidInput
  /// naming the field ("Pid::configure: kp is not finite", "... u_min > u_max", ...).
  void configure(const PidConfig& config, double Ts);

  /// One sample: reference r, measurement y, feedforward added to the output before the limits.
  /// Returns the saturated command u[k]. NaN inputs propagate to the output (the safety monitor
  /// upstream catches them); the state is not corrupted beyond the next reset/initialise.
  double step(double r, double y, double feedforward = 0.0) noexcept;

  /// Zero state: I = 0, D = 0, and the derivative's previous error e_d taken from the first step.
  void reset() noexcept;

  /// Bumpless start: state such that the next step(r, y, feedforward) returns u0 (if u0 is inside
  /// the limits): D = 0, e_d[k−1] = c·r − y, I = u0 − Kp·(b·r − y) − feedforward.
  void initialise(double u0, double r, double y, double feedforward = 0.0) noexcept;

  /// Changes Kp, Ki, Kd between steps (noexcept: may be called from the loop thread). Returns
  /// false and keeps the old gains if a value is not finite or negative. With
  /// bumpless_gain_change the integral absorbs (Kp_old − Kp_new)·(b·r − y) of the last step.
  bool set_gains(double kp, double ki, double kd) noexcept;

  double integral() const noexcept { return i_; }         ///< I[k] (output units)
  double derivative() const noexcept { return d_; }       ///< D[k] of the last step
  double unsaturated() const noexcept { return v_; }      ///< v[k] of the last step
  bool saturated() const noexcept { return saturated_; }  ///< u[k] ≠ v[k] at the last step
  const PidConfig& config() const noexcept { return cfg_; }
  double sample_time() const noexcept { return h_; }
  double tracking_time_constant() const noexcept { return tt_; }  ///< Tt in use (back-calc.)

 private:
  void compute_coefficients() noexcept;

  PidConfig cfg_{};
  double h_ = 0.0;
  double tt_ = 0.0;
  // coefficients (Åström–Hägglund §3.7 names)
  double bi_ = 0.0;  ///< Ki·h
  double ad_ = 0.0;  ///< derivative filter pole
  double bd_ = 0.0;  ///< derivative filter gain
  double ao_ = 0.0;  ///< h/Tt
  // state
  double i_ = 0.0;
  double d_ = 0.0;
  double ed_prev_ = 0.0;
  bool have_prev_ = false;
  double v_ = 0.0;
  bool saturated_ = false;
  double last_p_error_ = 0.0;  ///< b·r − y of the last step (bumpless gain change)
};

// Inline: a six-axis controller calls six of these per sample.
inline double Pid::step(double r, double y, double feedforward) noexcept {
  const double e = r - y;
  const double ep = cfg_.setpoint_weight_p * r - y;
  const double ed = cfg_.setpoint_weight_d * r - y;
  if (!have_prev_) {  // after reset: no derivative kick from the jump 0 → first sample
    ed_prev_ = ed;
    have_prev_ = true;
  }
  const double p = cfg_.kp * ep;
  d_ = ad_ * d_ + bd_ * (ed - ed_prev_);
  ed_prev_ = ed;
  last_p_error_ = ep;

  v_ = p + i_ + d_ + feedforward;
  const double u = std::clamp(v_, cfg_.u_min, cfg_.u_max);
  // std::clamp returns v_ for NaN (comparisons false): NaN propagates, as documented.
  saturated_ = (u != v_) && !std::isnan(v_);

  switch (cfg_.anti_windup) {
    case AntiWindup::kNone:
      i_ += bi_ * e;
      break;
    case AntiWindup::kBackCalculation:
      // Å–H eq. 3.23: dI/dt = Ki·e + (u − v)/Tt, forward Euler.
      i_ += bi_ * e + ao_ * (u - v_);
      break;
    case AntiWindup::kConditionalIntegration: {
      const bool winding_up = (v_ > cfg_.u_max && e > 0.0) || (v_ < cfg_.u_min && e < 0.0);
      if (!winding_up) i_ += bi_ * e;
      break;
    }
  }
  return u;
}

}  // namespace maglev::rt
