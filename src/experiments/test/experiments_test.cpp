#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "core/errors.h"
#include "experiments/config.h"
#include "experiments/matrix.h"
#include "experiments/reproduce.h"

namespace maglev::experiments {
namespace {

Configuration small_config() {
  Configuration c = default_configuration();
  c.experiment.controllers = {"pid", "mrhinf_preshaped"};
  c.experiment.omega_over_pi = {4.0};
  c.experiment.periods = 1;
  c.experiment.transient_s = 0.3;
  c.experiment.figures = false;
  return c;
}

// Same configuration → same numbers, whatever the number of workers.
TEST(Matrix, DeterministicAndIndependentOfWorkers) {
  Configuration c = small_config();
  const auto cases = paper_matrix(c.experiment);
  ASSERT_EQ(cases.size(), 4u);
  const MatrixResult a = run_matrix(c, cases, make_manipulator_controller);
  c.experiment.workers = 1;
  const MatrixResult b = run_matrix(c, cases, make_manipulator_controller);
  const Json ja = results_json(c, a, nullptr)["runs"], jb = results_json(c, b, nullptr)["runs"];
  EXPECT_EQ(dump_json(ja), dump_json(jb));
  for (std::size_t i = 0; i < a.runs.size(); ++i)
    EXPECT_EQ(a.runs[i].result.trace, b.runs[i].result.trace);
  // Common random numbers: both controllers of a scenario share its seed.
  EXPECT_EQ(a.runs[0].seed, a.runs[1].seed);
  EXPECT_NE(a.runs[0].seed, a.runs[2].seed);
}

// SYSTEM.md's "small independent check": x and y, linear, 10 kHz, K_a·K_s = 800, 10 % model
// error (true stiffness ×1.1, force gain ×0.9: the reading that reproduces its PID numbers, found
// with Octave: `P = c2d(0.9*g/(s^2+a1 s+1.1*a0), 1e-4); S = feedback(1, P*c2d(C,1e-4,'tustin')/z)`
// gives |S|·r = 1.72/1.84 µm (x/y) at π/2 and 15.9/17.0 µm at 4π, i.e. √(rms_x² + rms_y²) =
// 1.78 and 16.45 µm). SYSTEM.md: PID 1.8 → 16.5 µm; MR-H∞ pre-shaped 2.9 → 3.3 µm. "RMS" there is
// the RMS of the error vector's length √(e_x² + e_y²). Our PID (manipulator's, backward-difference
// derivative) and MR-H∞ (Kalman velocity estimate) differ in details from that check's; the
// tolerance is 10 % (the two derivative/estimator realisations and the amplifier lag ≪ 1 %).
TEST(Matrix, SystemMdSmallIndependentCheck) {
  Configuration c = default_configuration();
  c.sim.stiffness_error = 0.1;
  c.sim.damping_error = 0.0;
  c.sim.force_gain_error = -0.1;
  c.sim.cross_coupling = 0;
  c.sim.gap_force_exponent = 0;
  c.sim.sensor_noise_m = 0;
  c.sim.sensor_noise_rad = 0;
  c.sim.adc_bits = 0;
  c.sim.amplifier_bandwidth_hz = 1e6;
  // SYSTEM.md's check takes the PID error-driven (derivative on e); manipulator's default
  // differentiates the measurement only (setpoint_weight_d = 0), which leaves 22.6 µm at 4π.
  c.controller.pid.axes[0].setpoint_weight_d = 1.0;
  c.controller.pid.axes[1].setpoint_weight_d = 1.0;
  c.experiment.controllers = {"pid", "mrhinf_preshaped"};
  c.experiment.omega_over_pi = {0.5, 4.0};
  c.experiment.disturbance = "off";
  c.experiment.periods = 1;
  c.experiment.transient_s = 1.5;
  auto vec = [](const sim::ErrorStats& s) { return std::hypot(s.rms_x, s.rms_y) * 1e6; };
  // SYSTEM.md does not say how its check obtains q̇ for eq. 8. A model-free estimate, the
  // filtered difference (1 kHz), reproduces its MR-H∞ numbers. The project's default Kalman
  // estimator uses the design model, which is 10 % off here, and raises the floor (seen: 3.58 →
  // 4.13 µm): checked below as a difference, not as agreement.
  c.controller.estimator.kind = manipulator::VelocityEstimatorKind::kFilteredDifference;
  const MatrixResult r = run_matrix(c, paper_matrix(c.experiment), make_manipulator_controller);
  const double pid_slow = vec(r.runs[0].result.vs_path), pre_slow = vec(r.runs[1].result.vs_path);
  const double pid_fast = vec(r.runs[2].result.vs_path), pre_fast = vec(r.runs[3].result.vs_path);
  std::printf("SYSTEM.md check: PID %.3f -> %.3f um, MR-Hinf pre-shaped %.3f -> %.3f um\n",
              pid_slow, pid_fast, pre_slow, pre_fast);
  constexpr double kTol = 0.10;
  EXPECT_NEAR(pid_slow / 1.78, 1.0, kTol);
  EXPECT_NEAR(pid_fast / 16.45, 1.0, kTol);
  // Seen: 2.90 → 3.23 µm against SYSTEM.md's 2.9 → 3.3 (rounded to two digits: ±2 %). The same
  // 10 % as for PID covers the discretization of eq. 16 and the estimator's filter, which
  // SYSTEM.md does not state.
  EXPECT_NEAR(pre_slow / 2.9, 1.0, kTol);
  EXPECT_NEAR(pre_fast / 3.3, 1.0, kTol);

  // With the model-based (Kalman) estimate the floor is higher: the estimator's model error
  // enters the velocity feedback of eq. 8.
  c.controller.estimator.kind = manipulator::VelocityEstimatorKind::kKalman;
  c.experiment.controllers = {"mrhinf_preshaped"};
  c.experiment.omega_over_pi = {0.5};
  const MatrixResult k = run_matrix(c, paper_matrix(c.experiment), make_manipulator_controller);
  const double kalman_slow = vec(k.runs[0].result.vs_path);
  std::printf("  with the Kalman estimate: %.3f um at pi/2\n", kalman_slow);
  EXPECT_GT(kalman_slow, 1.1 * pre_slow);

  // With a perfect model SYSTEM.md's MR-H∞ error "falls to ≈ 0.004 µm" (seen: 0.005 µm, both
  // estimators; what remains is the one sample of delay). Bound: 0.01 µm, 300× below the
  // model-error floor above.
  c.sim.stiffness_error = 0;
  c.sim.force_gain_error = 0;
  const MatrixResult p = run_matrix(c, paper_matrix(c.experiment), make_manipulator_controller);
  EXPECT_LT(vec(p.runs[0].result.vs_path), 0.01);
}

}  // namespace
}  // namespace maglev::experiments

namespace maglev::experiments {
namespace {

// reusing_factory: a controller lent again after a run (reset by the next run) gives bitwise the
// results of one constructed anew, and each distinct configuration is built once. One worker,
// so that every run after the first of its controller reuses the instance; the sweep point's
// different K_a gives a different configuration (its own instance).
TEST(ReusingFactory, ReusedControllersGiveBitwiseTheResultsOfFreshOnes) {
  Configuration c = small_config();
  c.experiment.controllers = {"pid", "mrhinf", "mrhinf_preshaped"};
  c.experiment.omega_over_pi = {2.0, 4.0};
  c.experiment.transient_s = 0.1;
  c.experiment.workers = 1;
  std::vector<RunCase> cases = paper_matrix(c.experiment);  // 2 ω × 2 disturbance × 3
  RunCase other = cases[1];                                 // mrhinf at another K_a·K_s
  other.ka_ks_xy = 400.0;
  other.model_error = 0.1;
  other.sweep_point = 0;
  cases.push_back(other);
  cases.push_back(other);
  int fresh_builds = 0;
  const ControllerFactory counting = [&](const std::string& n,
                                         const manipulator::ManipulatorModel& m,
                                         const manipulator::ControllerConfig& cc) {
    ++fresh_builds;
    return make_manipulator_controller(n, m, cc);
  };
  const MatrixResult fresh = run_matrix(c, cases, counting);
  ASSERT_EQ(fresh_builds, static_cast<int>(cases.size()));
  const ReusingFactory reuse = reusing_factory(make_manipulator_controller);
  const MatrixResult reused = run_matrix(c, cases, reuse.factory);
  EXPECT_EQ(reuse.built(), 4);  // pid, mrhinf, mrhinf_preshaped, mrhinf at K_a·K_s = 400
  ASSERT_EQ(fresh.runs.size(), reused.runs.size());
  for (std::size_t i = 0; i < fresh.runs.size(); ++i) {
    const sim::RunResult &a = fresh.runs[i].result, &b = reused.runs[i].result;
    EXPECT_EQ(a.trace, b.trace) << "run " << i;  // bitwise, every recorded sample
    EXPECT_EQ(a.vs_path.rms_x, b.vs_path.rms_x) << "run " << i;
    EXPECT_EQ(a.vs_path.max_y, b.vs_path.max_y) << "run " << i;
    EXPECT_EQ(a.vs_model.rms_x, b.vs_model.rms_x) << "run " << i;
    EXPECT_EQ(a.vs_model.samples, b.vs_model.samples) << "run " << i;
    EXPECT_EQ(a.tripped, b.tripped) << "run " << i;
  }
  EXPECT_EQ(dump_json(results_json(c, fresh, nullptr)["runs"]),
            dump_json(results_json(c, reused, nullptr)["runs"]));
}

}  // namespace
}  // namespace maglev::experiments

namespace maglev::experiments {
namespace {

// A kind added by one row of manipulator/controller_kinds.h (pid_ff) is selectable by name in
// [experiment].controllers and [simulate].controller, runs in both, and is not in the default
// matrix (whose results it leaves alone). On the simulated machine (10 % model error, amplifier
// lag, noise) its feedforward is off by the model error, so it tracks better than PID but not
// perfectly: at 4π PID's error is the loop's |S|·r, the feedforward's residual a fraction of it.
TEST(ControllerKinds, AKindAddedToTheTableIsSelectableAndRuns) {
  for (const auto& name : default_configuration().experiment.controllers) EXPECT_NE(name, "pid_ff");
  const Configuration c = configuration_from_toml(
      config::parse_toml_text("[experiment]\ncontrollers = [\"pid\", \"pid_ff\"]\n"
                              "omega_over_pi = [4.0]\nperiods = 1\ntransient_s = 0.3\n"
                              "disturbance = \"off\"\nfigures = false\n"
                              "[simulate]\ncontroller = \"pid_ff\"\nduration_s = 0.4\n"
                              "transient_s = 0.3\n",
                              "t.toml"),
      "t.toml");
  const MatrixResult r = run_matrix(c, paper_matrix(c.experiment), make_manipulator_controller);
  ASSERT_EQ(r.runs.size(), 2u);
  EXPECT_EQ(r.runs[1].run.controller, "pid_ff");
  EXPECT_FALSE(r.runs[1].has_model);
  EXPECT_FALSE(r.runs[1].result.tripped);
  EXPECT_LT(rms_xy(r.runs[1].result.vs_path), 0.5 * rms_xy(r.runs[0].result.vs_path));

  const std::string dir = ::testing::TempDir() + "maglev_pid_ff_simulate";
  const SimulateSummary s = simulate(c, dir);
  EXPECT_EQ(s.summary["controller"], "pid_ff");
  EXPECT_FALSE(s.summary.contains("rms_um_vs_model"));
}

}  // namespace
}  // namespace maglev::experiments
