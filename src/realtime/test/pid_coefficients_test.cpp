// rt::pid_coefficients: the closed forms of the file comment of realtime/pid.h, and exactly the
// coefficients Pid::step runs with.
#include <gtest/gtest.h>

#include "realtime/pid.h"

namespace maglev::rt {
namespace {

TEST(PidCoefficients, AreTheClosedFormsOfBothDerivativeMethods) {
  PidConfig c;
  c.ki = 100.0;
  c.kd = 0.04;
  c.derivative_filter_tf = 8e-5;
  const double h = 1e-4;
  const PidCoefficients b = pid_coefficients(c, h);
  EXPECT_DOUBLE_EQ(b.bi, 100.0 * 1e-4);
  EXPECT_DOUBLE_EQ(b.ad, 8e-5 / 1.8e-4);
  EXPECT_DOUBLE_EQ(b.bd, 0.04 / 1.8e-4);
  c.derivative_method = DerivativeMethod::kTustin;
  const PidCoefficients t = pid_coefficients(c, h);
  EXPECT_DOUBLE_EQ(t.bi, b.bi);
  EXPECT_DOUBLE_EQ(t.ad, (1.6e-4 - 1e-4) / (1.6e-4 + 1e-4));
  EXPECT_DOUBLE_EQ(t.bd, 2.0 * 0.04 / (1.6e-4 + 1e-4));
}

// An error step through a P-free PID: I grows by bi per sample and D follows its recursion with
// ad and bd, bit for bit, for both methods.
TEST(PidCoefficients, AreWhatStepRunsWith) {
  for (DerivativeMethod m : {DerivativeMethod::kBackwardDifference, DerivativeMethod::kTustin}) {
    PidConfig c;
    c.ki = 50.0;
    c.kd = 0.02;
    c.setpoint_weight_d = 1.0;
    c.derivative_filter_tf = tf_from_cutoff_hz(2000.0);
    c.derivative_method = m;
    c.anti_windup = AntiWindup::kNone;
    const double h = 1e-4;
    Pid pid;
    pid.configure(c, h);
    const PidCoefficients k = pid_coefficients(c, h);
    double integral = 0.0, d = 0.0, e_prev = 0.0;
    for (int n = 0; n < 20; ++n) {
      const double e = n == 0 ? 0.0 : 1.0;
      d = k.ad * d + k.bd * (e - e_prev);
      EXPECT_EQ(pid.step(e, 0.0), integral + d) << n;
      integral += k.bi * e;
      e_prev = e;
    }
  }
}

}  // namespace
}  // namespace maglev::rt
