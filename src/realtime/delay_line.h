#pragma once
/// @file One sample of computation delay (SYSTEM.md "Run": sensor → control → actuator, one sample
/// of computation delay, zero-order hold on the output).
///
/// On the machine the command computed from the sample y[k] reaches the DAC at the next tick,
/// t = (k+1)·Ts: the plant sees u_applied[k] = u[k−1]. Exactly ONE component may model this, or
/// the loop has two samples of delay. In this project:
///   - the simulated plant (sim) models it, with a DelayLine on the command it receives through
///     rt::IoPort::write() — it is a property of the machine's timing, not of the control law;
///   - the real-time controllers (realtime, manipulator) do NOT delay their output in the loop;
///   - design and analysis code that closes a loop without the simulator (e.g. discretized
///     closed-loop poles, lsim of controller + plant) appends the delay explicitly, either with
///     DiscreteFilterOptions::one_sample_delay or with the z⁻¹ in the interconnection.
#include <cstddef>

namespace maglev::rt {

/// y[k] = x[k − 1]: returns the value pushed at the previous step (initially `initial`). T is any
/// copyable value type (double, AxisVector). noexcept and allocation-free.
template <class T>
class DelayLine {
 public:
  explicit DelayLine(const T& initial = T{}) : held_(initial) {}
  /// Pushes `x` and returns the value pushed at the previous call.
  T step(const T& x) noexcept {
    T out = held_;
    held_ = x;
    return out;
  }
  /// The value the next step() returns.
  const T& held() const noexcept { return held_; }
  void reset(const T& initial = T{}) noexcept { held_ = initial; }

 private:
  T held_;
};

}  // namespace maglev::rt
