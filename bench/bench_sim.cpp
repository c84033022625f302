// Closed-loop simulation speed: controller-steps per second on one core.
// Each iteration is one sample: sensor (noise, ADC) → controller.step → actuator (delay,
// saturation) → plant (sub-steps of the exact zoh map, gap nonlinearity, strings when on).
//
// BM_ClosedLoopSteps: the sim tests' local PID on the paper model (the simulator's own cost).
// BM_ConfiguredController: the real controllers of config/default.toml (= the built-in
// defaults) through manipulator::make_controller, on the configured [sim] (2 sub-steps), a
// 0.3 mm circle at π rad/s with the trace recorded every 10 samples, as `maglev reproduce` runs
// them. Construction (and the H∞ syntheses on z, ψ, φ) happens once, outside the timing.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <numbers>
#include <vector>

#include "experiments/config.h"
#include "experiments/matrix.h"
#include "sim/closed_loop.h"
#include "test_support/paper_model.h"

namespace {

using namespace maglev;

void BM_ClosedLoopSteps(benchmark::State& state) {
  const sim::DesignModel m = sim::testing::paper_model();
  sim::SimConfig c;
  c.substeps = static_cast<int>(state.range(0));
  sim::SimulatedManipulator machine(m, c, sim::DisturbanceConfig{}, 1e-4);
  auto pid = sim::testing::table1_pid(m, 1e-4);
  sim::RunSpec spec;
  spec.duration_s = 1.0;
  spec.disturbance = state.range(1) != 0;
  spec.record_every = 10;
  std::int64_t steps = 0;
  for (auto _ : state) {
    const sim::RunResult r = sim::run_closed_loop(pid, machine, spec);
    steps += r.steps;
    benchmark::DoNotOptimize(r.vs_path.rms_x);
  }
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}
double fastest_time(const std::vector<double>& v);
double fastest_rate(const std::vector<double>& v);

BENCHMARK(BM_ClosedLoopSteps)
    ->ArgNames({"substeps", "strings"})
    ->ComputeStatistics("min", fastest_time)
    ->ComputeStatistics("max", fastest_rate)
    ->Args({1, 0})
    ->Args({2, 0})
    ->Args({1, 1})
    ->Args({2, 1})
    ->Unit(benchmark::kMillisecond);

const char* const kControllers[] = {"pid", "mrhinf", "mrhinf_preshaped", "mrhinf_synth"};

void BM_ConfiguredController(benchmark::State& state) {
  const experiments::Configuration cfg = experiments::default_configuration();
  const std::string name = kControllers[state.range(0)];
  experiments::RunController built =
      experiments::make_manipulator_controller(name, cfg.model, cfg.controller);
  const double Ts = cfg.controller.sample_time();
  sim::SimulatedManipulator machine(experiments::design_model(cfg.model), cfg.sim, cfg.disturbance,
                                    Ts);
  sim::RunSpec spec;
  spec.path.kind = sim::PathKind::kCircle;
  spec.path.radius_m = cfg.experiment.radius_m;
  spec.path.omega_rad_s = std::numbers::pi;
  spec.path.ramp_s = cfg.experiment.ramp_s;
  spec.duration_s = 1.0;
  spec.transient_s = 0.5;
  spec.disturbance = state.range(1) != 0;
  spec.record_every = cfg.experiment.record_every;
  std::int64_t steps = 0;
  for (auto _ : state) {
    const sim::RunResult r =
        sim::run_closed_loop(*built.controller, machine, spec, built.model.get());
    if (r.tripped) {
      state.SkipWithError("controller tripped");
      break;
    }
    steps += r.steps;
    benchmark::DoNotOptimize(r.vs_path.rms_x);
  }
  state.SetLabel(name);
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}
// On a shared machine run with --benchmark_repetitions=N: "fastest" is the best repetition
// (the least disturbed by other processes), for time and steps_per_s alike.
double fastest_time(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }
double fastest_rate(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }

BENCHMARK(BM_ConfiguredController)
    ->ArgNames({"controller", "strings"})
    ->ComputeStatistics("min", fastest_time)
    ->ComputeStatistics("max", fastest_rate)
    ->ArgsProduct({{0, 1, 2, 3}, {0, 1}})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
