// One step() of the six-axis controllers (the goal: ≤ 1 µs per step, estimator
// included, against the 100 µs budget of a 10 kHz loop). The measurement follows a 0.3 mm
// circle so that no safety trip short-cuts the work. No SLICOT peer: nothing comparable exists.
#include <benchmark/benchmark.h>

#include <cmath>

#include "manipulator/controllers.h"
#include "manipulator/design.h"

namespace {

using namespace maglev;
using namespace maglev::manipulator;

void run(benchmark::State& state, ManipulatorController& c, const ManipulatorModel& m) {
  rt::AxisVector y{}, u{};
  rt::Reference ref{};
  long k = 0;
  const double w = 4.0 * M_PI, r = 0.3e-3, ts = c.sample_time();
  for (auto _ : state) {
    const double t = static_cast<double>(k++ % 100000) * ts;
    ref.position[rt::kX] = r * std::cos(w * t) - r;
    ref.position[rt::kY] = r * std::sin(w * t);
    y[rt::kX] = m.axes[rt::kX].k_s * ref.position[rt::kX];
    y[rt::kY] = m.axes[rt::kY].k_s * ref.position[rt::kY];
    benchmark::DoNotOptimize(c.step(y, ref, u));
    benchmark::DoNotOptimize(u);
  }
  if (c.trip_reason() != rt::TripReason::kNone) state.SkipWithError("controller tripped");
}

void BM_SixAxisPidStep(benchmark::State& state) {
  const ManipulatorModel m;
  ControllerConfig c;
  c.kind = ControllerKind::kPid;
  auto ctl = make_controller(c, m);
  run(state, *ctl, m);
}
BENCHMARK(BM_SixAxisPidStep);

void BM_SixAxisMrHinfStep(benchmark::State& state) {
  const ManipulatorModel m;
  ControllerConfig c;
  // eq. 16 (4 states) on every axis: the same work per axis as the synthesised 4-state parts.
  std::array<HinfPart, kAxes> parts;
  for (int i = 0; i < kAxes; ++i)
    parts[static_cast<std::size_t>(i)] =
        published_hinf_part(m, c, has_published_hinf(i) ? i : int(rt::kX));
  SixAxisMrHinf ctl;
  ctl.configure(m, c, parts, true, "mrhinf_preshaped");
  run(state, ctl, m);
}
BENCHMARK(BM_SixAxisMrHinfStep);

}  // namespace

BENCHMARK_MAIN();
