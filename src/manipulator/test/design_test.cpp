// The design's discrete PID is the realtime PID: rt::Pid::step off saturation, for every
// derivative method the configuration names.
#include "manipulator/design.h"

#include <gtest/gtest.h>

#include <cmath>

#include "realtime/pid.h"

namespace maglev::manipulator {
namespace {

/// u[k] of the discrete system driven by e from rest.
std::vector<double> response(const lti::StateSpace& s, const std::vector<double>& e) {
  Vector x = Vector::Zero(s.nx());
  std::vector<double> u;
  for (double ek : e) {
    u.push_back((s.C() * x)(0) + s.D()(0, 0) * ek);
    x = s.A() * x + s.B().col(0) * ek;
  }
  return u;
}

/// u[k] of the six-axis PID's realtime PID of `axis` regulating at r = 0 (e = −y).
std::vector<double> realtime_response(const ControllerConfig& c, int axis,
                                      const std::vector<double>& e) {
  rt::Pid pid;
  pid.configure(realtime_pid_config(c, axis), c.sample_time());
  std::vector<double> u;
  for (double ek : e) u.push_back(pid.step(0.0, -ek));
  return u;
}

TEST(DiscretePid, IsTheRealtimePidForEveryDerivativeMethod) {
  // A small error that starts at 0 (the realtime PID takes no derivative kick at its first
  // sample) and keeps every command far inside ±10 V.
  std::vector<double> e(400);
  for (std::size_t k = 1; k < e.size(); ++k)
    e[k] = 1e-3 * (std::sin(0.05 * k) + 0.5 * std::sin(0.9 * k));
  std::vector<double> by_method[2];
  for (DerivativeMethod m : {DerivativeMethod::kBackwardDifference, DerivativeMethod::kTustin}) {
    ControllerConfig c;
    c.pid.derivative_method = m;
    for (int axis = 0; axis < kAxes; ++axis) {
      const std::vector<double> u = response(discrete_pid(c, axis), e);
      const std::vector<double> v = realtime_response(c, axis, e);
      double scale = 0.0;
      for (double x : v) scale = std::max(scale, std::abs(x));
      // The companion realisation and the direct recursion round differently: 400 steps of
      // O(1e4)-scaled coefficients stay within 1e-9 of the command's scale.
      for (std::size_t k = 0; k < e.size(); ++k)
        ASSERT_NEAR(u[k], v[k], 1e-9 * scale) << axis_name(axis) << " k = " << k;
      if (axis == rt::kX) by_method[static_cast<int>(m)] = u;
    }
  }
  // The configured method reaches the design: the two derivatives differ far beyond rounding.
  double diff = 0.0;
  for (std::size_t k = 0; k < e.size(); ++k)
    diff = std::max(diff, std::abs(by_method[0][k] - by_method[1][k]));
  EXPECT_GT(diff, 1e-4);
}

}  // namespace
}  // namespace maglev::manipulator
