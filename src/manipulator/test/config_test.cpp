// Configuration: defaults as documented, round trip through TOML, and every kind of bad input
// refused with InvalidInput "what, section.key in file".
#include "manipulator/config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/errors.h"

namespace maglev::manipulator {
namespace {

using ::testing::HasSubstr;

toml::table parse(std::string_view text) {
  return toml::parse(text, std::string_view("test.toml"));
}

std::string controller_error(std::string_view text) {
  ControllerConfig c;
  try {
    from_toml(parse(text), "config.toml", c);
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "";
}

std::string model_error(std::string_view text) {
  ManipulatorModel m;
  try {
    from_toml(parse(text), "config.toml", m);
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "";
}

TEST(Config, DefaultsAreThePapersNumbers) {
  const ManipulatorModel m;
  // eq. 1 (PAPER.md) on x, y, θ.
  EXPECT_DOUBLE_EQ(m.axes[rt::kX].c_m, -6.4);
  EXPECT_DOUBLE_EQ(m.axes[rt::kX].k_m, -523.0);
  EXPECT_DOUBLE_EQ(m.axes[rt::kX].k_f, 2.2);
  EXPECT_DOUBLE_EQ(m.axes[rt::kTheta].k_m, -366.8);
  // K_a·K_s defaults: 800 on x, y (SYSTEM.md's geometric middle), 42 on θ.
  EXPECT_DOUBLE_EQ(m.axes[rt::kX].ka_ks(), 800.0);
  EXPECT_DOUBLE_EQ(m.axes[rt::kY].ka_ks(), 800.0);
  EXPECT_DOUBLE_EQ(m.axes[rt::kTheta].ka_ks(), 42.0);
  const ControllerConfig c;
  EXPECT_EQ(c.kind, ControllerKind::kMrHinf);
  EXPECT_DOUBLE_EQ(c.sample_rate_hz, 10000.0);
  // Table 1.
  EXPECT_DOUBLE_EQ(c.pid.axes[rt::kTheta].kp, 6.8);
  EXPECT_DOUBLE_EQ(c.pid.axes[rt::kTheta].kd, 0.055);
  EXPECT_DOUBLE_EQ(c.weights.w2_pole, 50000.0);
}

TEST(Config, RoundTripThroughTomlText) {
  DesignConfig c;
  c.controller.kind = ControllerKind::kMrHinfSynth;
  c.controller.sample_rate_hz = 5000.0;
  c.controller.pid.axes[rt::kZ].kp = 1.25;
  c.controller.reference_model.zeta[rt::kY] = 0.7;
  c.model.axes[rt::kPhi].c_m = 3.1;
  c.controller.estimator.kind = VelocityEstimatorKind::kFilteredDifference;
  const std::string text = toml_text(to_toml(c));
  const DesignConfig back = design_config_from_toml(parse(text), "rt.toml");
  EXPECT_EQ(toml_text(to_toml(back)), text);
  EXPECT_EQ(back.controller.kind, ControllerKind::kMrHinfSynth);
  EXPECT_DOUBLE_EQ(back.controller.sample_rate_hz, 5000.0);
  EXPECT_DOUBLE_EQ(back.controller.pid.axes[rt::kZ].kp, 1.25);
  EXPECT_DOUBLE_EQ(back.controller.reference_model.zeta[rt::kY], 0.7);
  EXPECT_DOUBLE_EQ(back.model.axes[rt::kPhi].c_m, 3.1);
  EXPECT_EQ(back.controller.estimator.kind, VelocityEstimatorKind::kFilteredDifference);
}

TEST(Config, AbsentKeysKeepDefaultsAndIntegersReadAsNumbers) {
  ControllerConfig c;
  from_toml(parse("sample_rate_hz = 20000\n[pid.x]\nkp = 4\n"), "config.toml", c);
  EXPECT_DOUBLE_EQ(c.sample_rate_hz, 20000.0);
  EXPECT_DOUBLE_EQ(c.pid.axes[rt::kX].kp, 4.0);
  EXPECT_DOUBLE_EQ(c.pid.axes[rt::kX].ki, 100.0);
}

TEST(Config, OutOfRangeNamesTheKey) {
  EXPECT_EQ(controller_error("sample_rate_hz = 500"),
            "value 500 out of range [1000, 20000], controller.sample_rate_hz in config.toml");
  EXPECT_THAT(controller_error("sample_rate_hz = 30000.0"),
              HasSubstr("out of range [1000, 20000], controller.sample_rate_hz"));
  EXPECT_EQ(controller_error("[reference_model]\nzeta = [0.9, 0.9, 0.9, 0.9, -1, 0.9]"),
            "value -1 out of range (0, 10], controller.reference_model.zeta[4] in config.toml");
  EXPECT_THAT(controller_error("[safety]\nrange = [0, 1, 1, 1, 1, 1]"),
              HasSubstr("(0, 1], controller.safety.range[0] in config.toml"));
  EXPECT_EQ(model_error("[theta]\nk_s = -1"),
            "value -1 out of range (0, 1e+07], model.theta.k_s in config.toml");
  EXPECT_THAT(controller_error("internal_delay_samples = 2"),
              HasSubstr("value 2 out of range [0, 1], controller.internal_delay_samples"));
  EXPECT_THAT(controller_error("[pid.x]\nderivative_filter_hz = 10000"),
              HasSubstr("out of range (0, 10000), controller.pid.x.derivative_filter_hz"));
}

TEST(Config, CrossChecksAgainstTheSampleRate) {
  EXPECT_EQ(controller_error("sample_rate_hz = 2000\n"),
            "value 2000 not below the Nyquist frequency sample_rate_hz/2 = 1000, "
            "controller.pid.x.derivative_filter_hz in config.toml");
  EXPECT_THAT(controller_error("[estimator]\ncutoff_hz = 4000\n"),
              HasSubstr(", controller.estimator.cutoff_hz in config.toml"));
  EXPECT_THAT(
      controller_error("sample_rate_hz = 1000\n[pid]\nx.derivative_filter_hz = 400\n"
                       "y.derivative_filter_hz = 400\nz.derivative_filter_hz = 400\n"
                       "psi.derivative_filter_hz = 400\nphi.derivative_filter_hz = 400\n"
                       "theta.derivative_filter_hz = 400\n[reference_model]\n"
                       "omega_n = [400, 90, 90, 90, 90, 90]\n[estimator]\ncutoff_hz = 200\n"),
      HasSubstr(", controller.reference_model.omega_n[0] in config.toml"));
}

TEST(Config, WrongTypesNameTheKey) {
  EXPECT_EQ(controller_error("sample_rate_hz = \"fast\""),
            "wrong type (expected a number), controller.sample_rate_hz in config.toml");
  EXPECT_EQ(controller_error("kind = \"lqg\""),
            "value \"lqg\" not one of pid | mrhinf | mrhinf_preshaped | mrhinf_synth | pid_ff, "
            "controller.kind in config.toml");
  EXPECT_THAT(controller_error("kind = 3"),
              HasSubstr("wrong type (expected a string), controller.kind"));
  EXPECT_THAT(controller_error("pid = 3"),
              HasSubstr("wrong type (expected a table), controller.pid"));
  EXPECT_THAT(controller_error("[pid]\nfeedforward = 1"),
              HasSubstr("wrong type (expected true or false), controller.pid.feedforward"));
  EXPECT_EQ(controller_error("[reference_model]\nomega_n = [90, 90]"),
            "wrong length (2 entries, expected 6), controller.reference_model.omega_n in "
            "config.toml");
  EXPECT_THAT(controller_error("internal_delay_samples = 0.5"),
              HasSubstr("wrong type (expected an integer), controller.internal_delay_samples"));
  EXPECT_THAT(controller_error("output_limit_v = nan"),
              HasSubstr("not a finite number, controller.output_limit_v"));
}

TEST(Config, UnknownKeysAreRefused) {
  EXPECT_EQ(controller_error("sample_rate = 10000"),
            "unknown key, controller.sample_rate in config.toml");
  EXPECT_THAT(controller_error("[pid.x]\nkq = 1"), HasSubstr("unknown key, controller.pid.x.kq"));
  EXPECT_THAT(controller_error("[pid.w]\nkp = 1"), HasSubstr("unknown key, controller.pid.w"));
  EXPECT_THAT(model_error("[x]\nmass = 1"), HasSubstr("unknown key, model.x.mass"));
  try {
    design_config_from_toml(parse("[modell]\n"), "c.toml");
    ADD_FAILURE() << "no error";
  } catch (const InvalidInput& e) {
    EXPECT_STREQ(e.what(), "unknown section, modell in c.toml");
  }
  // The sections of the layers above pass through the design reader.
  EXPECT_NO_THROW(design_config_from_toml(
      parse("[sim]\nanything = 1\n[disturbance]\n[experiment]\n[simulate]\n"), "c.toml"));
}

TEST(Config, ValidateCatchesStructsBuiltInCode) {
  ControllerConfig c;
  c.sample_rate_hz = 100.0;
  EXPECT_THROW(validate(c, "make_controller"), InvalidInput);
  ManipulatorModel m;
  m.axes[rt::kY].k_a = 0.0;
  try {
    validate(m, "make_controller");
    ADD_FAILURE();
  } catch (const InvalidInput& e) {
    EXPECT_EQ(std::string(e.what()),
              "value 0 out of range (0, 1000], model.y.k_a in make_controller");
  }
}

}  // namespace
}  // namespace maglev::manipulator
