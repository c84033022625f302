// PID (realtime/pid.h) on hand-computed step sequences. Every expected value below is worked out
// in the comment beside it from the discrete law of pid.h (Åström–Hägglund §3.7):
//   P = Kp·(b·r − y),  D[k] = ad·D[k−1] + bd·(e_d[k] − e_d[k−1]),  v = P + I + D + ff,
//   u = clamp(v),      I ← I + Ki·h·e + (anti-windup term).
// Most numbers are chosen to be exact in binary (halves, quarters), so the comparisons are exact
// unless a tolerance is named.
#include "realtime/pid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "core/errors.h"

namespace maglev::rt {
namespace {

// Values that are not exact in binary (e.g. 0.1, 2.5/7) pass through a few roundings.
constexpr double kFewRoundings = 8 * std::numeric_limits<double>::epsilon();

PidConfig pi_config(double kp, double ki) {
  PidConfig c;
  c.kp = kp;
  c.ki = ki;
  c.anti_windup = AntiWindup::kNone;
  return c;
}

TEST(Pid, ProportionalIntegralRampsByKiHPerStep) {
  // Kp = 2, Ki = 1, h = 0.5, r = 1, y = 0 → e = 1, P = 2.
  // k=0: u = 2 + 0 = 2,     I ← 0 + 1·0.5·1 = 0.5
  // k=1: u = 2 + 0.5 = 2.5, I ← 1.0
  // k=2: u = 3.0
  Pid pid;
  pid.configure(pi_config(2.0, 1.0), 0.5);
  EXPECT_EQ(pid.step(1.0, 0.0), 2.0);
  EXPECT_EQ(pid.step(1.0, 0.0), 2.5);
  EXPECT_EQ(pid.step(1.0, 0.0), 3.0);
  EXPECT_EQ(pid.integral(), 1.5);
}

// Kp = 1, Ki = 1, h = 0.5, limits ±1.5; e = +1 (r = 1, y = 0) for k = 0…4, then e = −1 (r = 0,
// y = 1, P = −1) for k = 5…7.
struct Sample {
  double r, y;
};
const std::vector<Sample> kWindupInput = {{1, 0}, {1, 0}, {1, 0}, {1, 0},
                                          {1, 0}, {0, 1}, {0, 1}, {0, 1}};

PidConfig windup_config(AntiWindup aw) {
  PidConfig c = pi_config(1.0, 1.0);
  c.u_min = -1.5;
  c.u_max = 1.5;
  c.anti_windup = aw;
  c.tracking_tt = 1.0;  // h/Tt = 0.5
  return c;
}

std::vector<double> run(Pid& pid, const std::vector<Sample>& in) {
  std::vector<double> u;
  for (const auto& s : in) u.push_back(pid.step(s.r, s.y));
  return u;
}

TEST(Pid, WithoutAntiWindupTheIntegralWindsUp) {
  // bi = 0.5.  I: 0 → 0.5 → 1.0 → 1.5 → 2.0 → 2.5 (never corrected)
  // k=0: v = 1 + 0   = 1   → u = 1
  // k=1: v = 1 + 0.5 = 1.5 → u = 1.5
  // k=2: v = 2.0 → 1.5;  k=3: v = 2.5 → 1.5;  k=4: v = 3.0 → 1.5
  // k=5 (P = −1): v = −1 + 2.5 = 1.5 → u = 1.5 (still stuck at the limit), I ← 2.0
  // k=6: v = −1 + 2.0 = 1.0;  k=7: v = −1 + 1.5 = 0.5
  Pid pid;
  pid.configure(windup_config(AntiWindup::kNone), 0.5);
  const std::vector<double> expected = {1, 1.5, 1.5, 1.5, 1.5, 1.5, 1.0, 0.5};
  EXPECT_EQ(run(pid, kWindupInput), expected);
}

TEST(Pid, BackCalculationTracksTheLimit) {
  // I ← I + 0.5·e + 0.5·(u − v)
  // k=0: v = 1,      u = 1,   I = 0 + 0.5 + 0            = 0.5
  // k=1: v = 1.5,    u = 1.5, I = 0.5 + 0.5 + 0          = 1.0
  // k=2: v = 2.0,    u = 1.5, I = 1.0 + 0.5 + 0.5·(−0.5) = 1.25
  // k=3: v = 2.25,   u = 1.5, I = 1.25 + 0.5 − 0.375     = 1.375
  // k=4: v = 2.375,  u = 1.5, I = 1.375 + 0.5 − 0.4375   = 1.4375
  // k=5: v = −1 + 1.4375 = 0.4375 (leaves the limit at once), I = 1.4375 − 0.5 = 0.9375
  // k=6: v = −1 + 0.9375 = −0.0625,                          I = 0.4375
  // k=7: v = −1 + 0.4375 = −0.5625
  Pid pid;
  pid.configure(windup_config(AntiWindup::kBackCalculation), 0.5);
  const std::vector<double> expected = {1, 1.5, 1.5, 1.5, 1.5, 0.4375, -0.0625, -0.5625};
  EXPECT_EQ(run(pid, kWindupInput), expected);
  EXPECT_EQ(pid.tracking_time_constant(), 1.0);
}

TEST(Pid, ConditionalIntegrationStopsIntegratingWhileSaturated) {
  // integrate unless (v > u_max and e > 0) or (v < u_min and e < 0)
  // k=0: v = 1,   u = 1,   I = 0.5
  // k=1: v = 1.5, u = 1.5 (v is AT the limit, not beyond), I = 1.0
  // k=2: v = 2.0 > 1.5 and e > 0: hold I = 1.0;  k=3, k=4 likewise (v = 2.0)
  // k=5: v = −1 + 1.0 = 0, u = 0,   I = 0.5
  // k=6: v = −0.5,                  I = 0
  // k=7: v = −1
  Pid pid;
  pid.configure(windup_config(AntiWindup::kConditionalIntegration), 0.5);
  const std::vector<double> expected = {1, 1.5, 1.5, 1.5, 1.5, 0.0, -0.5, -1.0};
  EXPECT_EQ(run(pid, kWindupInput), expected);
}

TEST(Pid, ConditionalIntegrationIntegratesWhenTheErrorLeadsBackInside) {
  // Saturated high (v > u_max) but e < 0 reduces v: integrate.
  // Kp = 0, Ki = 1, h = 0.5, limits ±1, feedforward 3 → v = I + 3 ≥ 3 > 1 always.
  // r = 0, y = 1 → e = −1: I = 0 → −0.5 → −1.0; u stays 1.
  PidConfig c = pi_config(0.0, 1.0);
  c.u_min = -1.0;
  c.u_max = 1.0;
  c.anti_windup = AntiWindup::kConditionalIntegration;
  Pid pid;
  pid.configure(c, 0.5);
  EXPECT_EQ(pid.step(0.0, 1.0, 3.0), 1.0);
  EXPECT_EQ(pid.integral(), -0.5);
  EXPECT_TRUE(pid.saturated());
  EXPECT_EQ(pid.unsaturated(), 3.0);
  EXPECT_EQ(pid.step(0.0, 1.0, 3.0), 1.0);
  EXPECT_EQ(pid.integral(), -1.0);
}

TEST(Pid, DefaultTrackingTimeConstantIsSqrtTiTd) {
  // Kp = 5, Ki = 100, Kd = 0.04 (PAPER Table 1, x): Ti = 0.05 s, Td = 0.008 s,
  // Tt = √(0.05·0.008) = √(4e-4) = 0.02 s.
  PidConfig c;
  c.kp = 5.0;
  c.ki = 100.0;
  c.kd = 0.04;
  c.derivative_filter_tf = tf_from_cutoff_hz(2000.0);
  Pid pid;
  pid.configure(c, 1e-4);
  EXPECT_NEAR(pid.tracking_time_constant(), 0.02, 0.02 * kFewRoundings);
  // PI: Tt = Ti = Kp/Ki = 0.05 s
  c.kd = 0.0;
  pid.configure(c, 1e-4);
  EXPECT_NEAR(pid.tracking_time_constant(), 0.05, 0.05 * kFewRoundings);
  // never below h
  c.kp = 1.0;
  c.ki = 1e6;  // Ti = 1e-6 s < h
  pid.configure(c, 1e-4);
  EXPECT_EQ(pid.tracking_time_constant(), 1e-4);
}

TEST(Pid, DerivativeOnMeasurementBackwardDifferenceStepResponse) {
  // Kd = 1, Tf = 0.3, h = 0.1 → ad = 0.3/0.4 = 0.75, bd = 1/0.4 = 2.5.
  // y steps 0 → 1 at k = 1 (r = 0): e_d = −y, Δe_d = −1 at k = 1.
  // D[0] = 0 (first sample after reset: no kick), D[1] = −2.5, D[k] = 0.75^(k−1)·(−2.5):
  //   −2.5, −1.875, −1.40625, −1.0546875
  PidConfig c;
  c.kd = 1.0;
  c.derivative_filter_tf = 0.3;
  Pid pid;
  pid.configure(c, 0.1);
  EXPECT_EQ(pid.step(0.0, 0.0), 0.0);
  const double expected[] = {-2.5, -1.875, -1.40625, -1.0546875};
  for (double e : expected) EXPECT_NEAR(pid.step(0.0, 1.0), e, 4 * kFewRoundings);
}

TEST(Pid, DerivativeFilterMatchesAnalyticDiscreteAndContinuousResponse) {
  // Analytic discrete response of the backward-difference filter to a unit measurement step:
  //   D[k] = −Kd/(Tf + h) · (Tf/(Tf + h))^(k−1),  k ≥ 1.
  // It approaches the continuous −(Kd/Tf)·exp(−t/Tf) as h/Tf → 0, with a relative error of
  // order h/Tf (backward difference is first-order accurate).
  const double kd = 0.04, tf = tf_from_cutoff_hz(2000.0), h = 1e-6;
  PidConfig c;
  c.kd = kd;
  c.derivative_filter_tf = tf;
  Pid pid;
  pid.configure(c, h);
  pid.step(0.0, 0.0);
  const double ad = tf / (tf + h);
  // The recursion multiplies by ad once per step: rounding grows by ~1 ulp per step.
  const int steps = 200;
  const double kRecursionTol = 4.0 * steps * std::numeric_limits<double>::epsilon();
  for (int k = 1; k <= steps; ++k) {
    const double d = pid.step(0.0, 1.0);
    const double discrete = -kd / (tf + h) * std::pow(ad, k - 1);
    EXPECT_NEAR(d, discrete, std::fabs(discrete) * kRecursionTol) << "k = " << k;
    const double t = k * h;
    const double continuous = -(kd / tf) * std::exp(-t / tf);
    // first-order method: |error| ≲ (k·h/Tf)·(h/Tf)·|D| + h/Tf·|D|; h/Tf ≈ 0.0126 here
    const double kFirstOrder = 3.0 * (h / tf) * (1.0 + t / tf);
    EXPECT_NEAR(d, continuous, std::fabs(continuous) * kFirstOrder) << "k = " << k;
  }
}

TEST(Pid, TustinDerivativeStepResponse) {
  // Kd = 1, Tf = 0.3, h = 0.1 → ad = (0.6 − 0.1)/(0.6 + 0.1) = 5/7, bd = 2/0.7 = 20/7.
  // Unit measurement step at k = 1: D[1] = −20/7, D[2] = −100/49, D[3] = −500/343.
  PidConfig c;
  c.kd = 1.0;
  c.derivative_filter_tf = 0.3;
  c.derivative_method = DerivativeMethod::kTustin;
  Pid pid;
  pid.configure(c, 0.1);
  pid.step(0.0, 0.0);
  EXPECT_NEAR(pid.step(0.0, 1.0), -20.0 / 7.0, 3 * kFewRoundings);
  EXPECT_NEAR(pid.step(0.0, 1.0), -100.0 / 49.0, 3 * kFewRoundings);
  EXPECT_NEAR(pid.step(0.0, 1.0), -500.0 / 343.0, 3 * kFewRoundings);
}

TEST(Pid, TustinWithoutFilterIsRejected) {
  PidConfig c;
  c.kd = 1.0;
  c.derivative_method = DerivativeMethod::kTustin;
  Pid pid;
  EXPECT_THROW(pid.configure(c, 1e-3), InvalidInput);
}

TEST(Pid, SetPointWeights) {
  // b = 0.5, Kp = 2, Ki = 1, h = 0.5, r = 1, y = 0.25:
  //   P = 2·(0.5·1 − 0.25) = 0.5, u[0] = 0.5; the integral uses the full error e = 0.75:
  //   I = 0.375, u[1] = 0.875.
  PidConfig c = pi_config(2.0, 1.0);
  c.setpoint_weight_p = 0.5;
  Pid pid;
  pid.configure(c, 0.5);
  EXPECT_EQ(pid.step(1.0, 0.25), 0.5);
  EXPECT_EQ(pid.step(1.0, 0.25), 0.875);
}

TEST(Pid, DerivativeSetPointWeight) {
  // c = 0: a reference step gives no derivative kick; c = 1: D[1] = bd·Δr = 2.5·1 (Kd = 1,
  // Tf = 0.3, h = 0.1 as above); c = 0.5: 1.25.
  for (double weight : {0.0, 1.0, 0.5}) {
    PidConfig c;
    c.kd = 1.0;
    c.derivative_filter_tf = 0.3;
    c.setpoint_weight_d = weight;
    Pid pid;
    pid.configure(c, 0.1);
    EXPECT_EQ(pid.step(0.0, 0.0), 0.0);
    EXPECT_NEAR(pid.step(1.0, 0.0), 2.5 * weight, kFewRoundings) << "c = " << weight;
  }
}

TEST(Pid, FeedforwardIsAddedBeforeTheLimitsAndSeenByAntiWindup) {
  // Kp = 1, r = 1, y = 0, ff = 0.5 → v = 1.5; limit 1.25 → u = 1.25.
  // Ki = 1, h = 0.5, Tt = 1: I = 0 + 0.5·1 + 0.5·(1.25 − 1.5) = 0.375.
  PidConfig c = windup_config(AntiWindup::kBackCalculation);
  c.u_max = 1.25;
  Pid pid;
  pid.configure(c, 0.5);
  EXPECT_EQ(pid.step(1.0, 0.0, 0.5), 1.25);
  EXPECT_EQ(pid.unsaturated(), 1.5);
  EXPECT_EQ(pid.integral(), 0.375);
  // without limits the feedforward passes straight through: P = 0, I = 0 → u = ff
  Pid free;
  free.configure(pi_config(1.0, 0.0), 0.5);
  EXPECT_EQ(free.step(0.0, 0.0, -0.75), -0.75);
}

TEST(Pid, BumplessInitialisation) {
  // initialise(u0 = 0.75, r = 1, y = 0.875, ff = 0.125) with Kp = 2, Ki = 4, Kd = 0.5:
  //   I = 0.75 − 2·(1 − 0.875) − 0.125 = 0.375, D = 0, e_d[−1] = −0.875.
  // step(1, 0.875, 0.125): P = 0.25, D = 0, v = 0.25 + 0.375 + 0 + 0.125 = 0.75 = u0.
  PidConfig c;
  c.kp = 2.0;
  c.ki = 4.0;
  c.kd = 0.5;
  c.derivative_filter_tf = 0.01;
  Pid pid;
  pid.configure(c, 0.001);
  pid.initialise(0.75, 1.0, 0.875, 0.125);
  EXPECT_EQ(pid.integral(), 0.375);
  EXPECT_EQ(pid.step(1.0, 0.875, 0.125), 0.75);
  // and from an arbitrary state, with non-binary numbers
  pid.step(0.3, 0.1);
  pid.step(0.2, -0.4);
  pid.initialise(0.123, 0.456, 0.789, 0.0);
  EXPECT_NEAR(pid.step(0.456, 0.789), 0.123, kFewRoundings);
}

TEST(Pid, GainChangeIsBumpless) {
  // Two identical loops with a constant error (r = 1, y = 0.5, b = 1 → ep = 0.5); at k = 3 one
  // changes Kp 2 → 4. With bumpless_gain_change the integral absorbs (2 − 4)·0.5 = −1, so the
  // output of the changed loop at k = 3 equals that of the unchanged loop (both 2·0.5 + I[3]).
  // Without it, u jumps by ΔKp·ep = 1.
  for (bool bumpless : {true, false}) {
    PidConfig c = pi_config(2.0, 1.0);
    c.bumpless_gain_change = bumpless;
    Pid a, b;
    a.configure(c, 0.5);
    b.configure(c, 0.5);
    for (int k = 0; k < 3; ++k) {
      a.step(1.0, 0.5);
      b.step(1.0, 0.5);
    }
    ASSERT_TRUE(b.set_gains(4.0, 1.0, 0.0));
    const double ua = a.step(1.0, 0.5);
    const double ub = b.step(1.0, 0.5);
    if (bumpless)
      EXPECT_EQ(ub, ua);
    else
      EXPECT_EQ(ub - ua, 1.0);
  }
}

TEST(Pid, IntegralGainChangeDoesNotJump) {
  // I is stored in output units: changing Ki changes only the future slope.
  // Kp = 0, Ki = 1, h = 0.5, e = 1: I = 0.5 after one step; Ki → 3: next u = 0.5 (not 1.5),
  // then 0.5 + 3·0.5 = 2.0.
  Pid pid;
  pid.configure(pi_config(0.0, 1.0), 0.5);
  pid.step(1.0, 0.0);
  ASSERT_TRUE(pid.set_gains(0.0, 3.0, 0.0));
  EXPECT_EQ(pid.step(1.0, 0.0), 0.5);
  EXPECT_EQ(pid.step(1.0, 0.0), 2.0);
}

TEST(Pid, InvalidGainsAreRefusedWithoutThrowing) {
  Pid pid;
  pid.configure(pi_config(1.0, 1.0), 0.5);
  EXPECT_FALSE(pid.set_gains(std::nan(""), 1.0, 0.0));
  EXPECT_FALSE(pid.set_gains(-1.0, 1.0, 0.0));
  EXPECT_EQ(pid.config().kp, 1.0);
}

TEST(Pid, ResetClearsTheState) {
  Pid pid;
  pid.configure(pi_config(1.0, 1.0), 0.5);
  pid.step(1.0, 0.0);
  pid.step(1.0, 0.0);
  pid.reset();
  EXPECT_EQ(pid.integral(), 0.0);
  EXPECT_EQ(pid.step(1.0, 0.0), 1.0);
}

TEST(Pid, ConfigureNamesTheBadField) {
  auto message = [](PidConfig c, double ts) -> std::string {
    Pid pid;
    try {
      pid.configure(c, ts);
    } catch (const InvalidInput& e) {
      return e.what();
    }
    return "";
  };
  PidConfig ok;
  EXPECT_NE(message(ok, 0.0).find("Ts"), std::string::npos);
  EXPECT_NE(message(ok, std::nan("")).find("Ts"), std::string::npos);
  PidConfig c = ok;
  c.kp = std::nan("");
  EXPECT_NE(message(c, 1e-3).find("kp"), std::string::npos);
  c = ok;
  c.ki = -1;
  EXPECT_NE(message(c, 1e-3).find("ki"), std::string::npos);
  c = ok;
  c.kd = std::numeric_limits<double>::infinity();
  EXPECT_NE(message(c, 1e-3).find("kd"), std::string::npos);
  c = ok;
  c.u_min = 1;
  c.u_max = 1;
  EXPECT_NE(message(c, 1e-3).find("u_min"), std::string::npos);
  c = ok;
  c.derivative_filter_tf = -1e-3;
  EXPECT_NE(message(c, 1e-3).find("derivative_filter_tf"), std::string::npos);
  c = ok;
  c.tracking_tt = 1e-4;  // < Ts
  EXPECT_NE(message(c, 1e-3).find("tracking_tt"), std::string::npos);
  c = ok;
  c.setpoint_weight_p = std::nan("");
  EXPECT_NE(message(c, 1e-3).find("setpoint_weight_p"), std::string::npos);
  EXPECT_EQ(message(ok, 1e-3), "");
}

TEST(Pid, TfFromCutoff) {
  // 1/(2π·1000 Hz) = 1.5915494309189535e-4 s
  EXPECT_NEAR(tf_from_cutoff_hz(1000.0), 1.5915494309189535e-4, 1.6e-4 * kFewRoundings);
  EXPECT_THROW(tf_from_cutoff_hz(0.0), InvalidInput);
}

}  // namespace
}  // namespace maglev::rt
