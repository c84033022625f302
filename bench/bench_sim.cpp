// Closed-loop simulation speed: controller-steps per second on one core (issue 5, "Speed").
// Each iteration is one sample: sensor (noise, ADC) → controller.step → actuator (delay,
// saturation) → plant (sub-steps of the exact zoh map, gap nonlinearity, strings when on).
#include <benchmark/benchmark.h>

#include "sim/closed_loop.h"
#include "sim/test/test_model.h"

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
BENCHMARK(BM_ClosedLoopSteps)
    ->Args({1, 0})
    ->Args({2, 0})
    ->Args({1, 1})
    ->Args({2, 1})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
