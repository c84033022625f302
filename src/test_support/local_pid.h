#pragma once
/// @file A test-local discrete controller (not the project's PID, which lives in realtime and
/// manipulator): per axis u = C(z)(K_s·p − y) with
///   C(z) = kp + ki·Ts·z/(z − 1) + kd·(1 − z⁻¹)/(τ + Ts (…)) — backward-Euler integral and a
/// backward-Euler filtered derivative, D[k] = (τ D[k−1] + kd (e[k] − e[k−1])) / (τ + Ts).
/// Its transfer function is known in closed form (c_of_z), so the simulator can be checked against
/// the frequency-response prediction of the sampled loop.
#include <array>
#include <complex>

#include "realtime/controller.h"

namespace maglev::sim::testing {

struct LocalPidAxis {
  double kp = 0, ki = 0, kd = 0, tau = 0;
};

class LocalPid final : public rt::Controller {
 public:
  LocalPid(std::array<LocalPidAxis, rt::kAxes> axes, std::array<double, rt::kAxes> ks, double Ts)
      : axes_(axes), ks_(ks), Ts_(Ts) {}
  rt::StepStatus step(const rt::AxisVector& y, const rt::Reference& ref,
                      rt::AxisVector& u) noexcept override {
    for (std::size_t i = 0; i < rt::kAxes; ++i) {
      const auto& a = axes_[i];
      const double e = ks_[i] * ref.position[i] - y[i];
      integ_[i] += a.ki * Ts_ * e;
      d_[i] = (a.tau * d_[i] + a.kd * (e - prev_[i])) / (a.tau + Ts_);
      prev_[i] = e;
      u[i] = a.kp * e + integ_[i] + d_[i];
    }
    return rt::StepStatus::kOk;
  }
  void reset() noexcept override {
    integ_ = {};
    d_ = {};
    prev_ = {};
  }
  void report_overrun() noexcept override {}
  rt::TripReason trip_reason() const noexcept override { return rt::TripReason::kNone; }
  double sample_time() const noexcept override { return Ts_; }

  /// C(z) of axis i at z.
  std::complex<double> c_of_z(int i, std::complex<double> z) const {
    const auto& a = axes_[static_cast<std::size_t>(i)];
    const std::complex<double> zi = 1.0 / z;
    return a.kp + a.ki * Ts_ / (1.0 - zi) + a.kd * (1.0 - zi) / (a.tau + Ts_ - a.tau * zi);
  }

 private:
  std::array<LocalPidAxis, rt::kAxes> axes_;
  std::array<double, rt::kAxes> ks_;
  double Ts_;
  rt::AxisVector integ_{}, d_{}, prev_{};
};

}  // namespace maglev::sim::testing
