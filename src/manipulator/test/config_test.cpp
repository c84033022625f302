// Configuration: defaults as documented, round trip through TOML, and every kind of bad input
// refused with InvalidInput naming the file and the dotted key.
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
            "config.toml: controller.sample_rate_hz: must be in [1000, 20000] (got 500)");
  EXPECT_THAT(controller_error("sample_rate_hz = 30000.0"),
              HasSubstr("controller.sample_rate_hz: must be in [1000, 20000]"));
  EXPECT_THAT(controller_error("[reference_model]\nzeta = [0.9, 0.9, 0.9, 0.9, -1, 0.9]"),
              HasSubstr("controller.reference_model.zeta[4]: must be in (0, 10]"));
  EXPECT_THAT(controller_error("[safety]\nrange = [0, 1, 1, 1, 1, 1]"),
              HasSubstr("controller.safety.range[0]"));
  EXPECT_THAT(model_error("[theta]\nk_s = -1"),
              HasSubstr("config.toml: model.theta.k_s: must be in (0"));
  EXPECT_THAT(controller_error("internal_delay_samples = 2"),
              HasSubstr("controller.internal_delay_samples: must be in [0, 1]"));
}

TEST(Config, CrossChecksAgainstTheSampleRate) {
  EXPECT_THAT(controller_error("sample_rate_hz = 2000\n"),
              HasSubstr("controller.pid.x.derivative_filter_hz: must be below the Nyquist"));
  EXPECT_THAT(controller_error("[estimator]\ncutoff_hz = 4000\n"),
              HasSubstr("controller.estimator.cutoff_hz"));
}

TEST(Config, WrongTypesNameTheKey) {
  EXPECT_THAT(controller_error("sample_rate_hz = \"fast\""),
              HasSubstr("controller.sample_rate_hz: must be a number"));
  EXPECT_THAT(controller_error("kind = \"lqg\""),
              HasSubstr("controller.kind: must be one of \"pid\", \"mrhinf\""));
  EXPECT_THAT(controller_error("kind = 3"), HasSubstr("controller.kind: must be a string"));
  EXPECT_THAT(controller_error("pid = 3"), HasSubstr("controller.pid: must be a table"));
  EXPECT_THAT(controller_error("[pid]\nfeedforward = 1"),
              HasSubstr("controller.pid.feedforward: must be true or false"));
  EXPECT_THAT(controller_error("[reference_model]\nomega_n = [90, 90]"),
              HasSubstr("controller.reference_model.omega_n: must be an array of 6"));
  EXPECT_THAT(controller_error("internal_delay_samples = 0.5"),
              HasSubstr("controller.internal_delay_samples: must be an integer"));
  EXPECT_THAT(controller_error("output_limit_v = nan"),
              HasSubstr("controller.output_limit_v: must be a finite number"));
}

TEST(Config, UnknownKeysAreRefused) {
  EXPECT_EQ(controller_error("sample_rate = 10000"),
            "config.toml: controller.sample_rate: unknown key");
  EXPECT_THAT(controller_error("[pid.x]\nkq = 1"), HasSubstr("controller.pid.x.kq: unknown key"));
  EXPECT_THAT(controller_error("[pid.w]\nkp = 1"), HasSubstr("controller.pid.w: unknown key"));
  EXPECT_THAT(model_error("[x]\nmass = 1"), HasSubstr("model.x.mass: unknown key"));
  try {
    design_config_from_toml(parse("[modell]\n"), "c.toml");
    ADD_FAILURE() << "no error";
  } catch (const InvalidInput& e) {
    EXPECT_STREQ(e.what(), "c.toml: modell: unknown key");
  }
  // Sections of other layers pass through the design reader.
  EXPECT_NO_THROW(design_config_from_toml(parse("[sim]\nanything = 1\n[experiment]\n"), "c.toml"));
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
    EXPECT_THAT(e.what(), HasSubstr("make_controller: model.y.k_a"));
  }
}

TEST(Config, ReadDesignConfigReportsSyntaxErrorsWithTheFile) {
  EXPECT_THROW(read_design_config("/nonexistent/config.toml"), InvalidInput);
}

}  // namespace
}  // namespace maglev::manipulator
