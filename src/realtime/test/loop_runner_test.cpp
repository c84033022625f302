// LoopRunner (realtime/loop_runner.h) against trivial IoPorts. The machine running the tests may
// be loaded (2 cores, other jobs): the assertions are on structure and invariants (every cycle
// accounted for, statistics ordered, overruns reported to the controller), not on tight jitter.
#include "realtime/loop_runner.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "core/errors.h"
#include "realtime/safety.h"
#include "realtime/test/allocation_counter.h"

namespace maglev::rt {
namespace {

/// Echo controller: u = y, counts the overruns reported; optional busy wait in one cycle.
class EchoController final : public Controller {
 public:
  explicit EchoController(double ts) : ts_(ts) {}
  StepStatus step(const AxisVector& y, const Reference& ref, AxisVector& u) noexcept override {
    if (steps_ == slow_cycle_) {  // slow whether tripped or not
      const auto until = std::chrono::steady_clock::now() + slow_for_;
      while (std::chrono::steady_clock::now() < until) {
      }
    }
    if (safety_.check(y, ref) != TripReason::kNone) {
      SafetyMonitor::safe_command(u);
      ++steps_;
      return StepStatus::kTripped;
    }
    u = y;
    ++steps_;
    return StepStatus::kOk;
  }
  void reset() noexcept override { safety_.reset(); }
  void report_overrun() noexcept override {
    ++overruns_;
    safety_.report_overrun();
  }
  TripReason trip_reason() const noexcept override { return safety_.reason(); }
  double sample_time() const noexcept override { return ts_; }

  void slow_down(std::int64_t cycle, std::chrono::microseconds d) {
    slow_cycle_ = cycle;
    slow_for_ = d;
  }
  std::int64_t steps_ = 0;
  std::int64_t overruns_ = 0;

 private:
  double ts_;
  SafetyMonitor safety_;
  std::int64_t slow_cycle_ = -1;
  std::chrono::microseconds slow_for_{0};
};

/// Records what the loop passes; y = a constant small value, so the safety check passes.
class RecordingPort final : public IoPort {
 public:
  void start(double ts) noexcept override {
    ts_ = ts;
    started_ = true;
  }
  void read(std::int64_t k, double t, AxisVector& y, Reference& ref) noexcept override {
    if (reads_ == 0) allocations_at_first_read_ = test::allocation_count();
    if (k <= last_k_) monotonic_ = false;
    if (std::fabs(t - static_cast<double>(k) * ts_) > 1e-12 * (1.0 + t)) on_grid_ = false;
    last_k_ = k;
    y.fill(value_);
    ref = Reference{};
    ++reads_;
  }
  void write(std::int64_t /*k*/, double /*t*/, const AxisVector& u) noexcept override {
    if (u[kX] != value_ && u[kX] != 0.0) echo_ok_ = false;
    ++writes_;
    allocations_at_last_write_ = test::allocation_count();
  }
  void stop() noexcept override { stopped_ = true; }

  double value_ = 0.5;
  double ts_ = 0.0;
  bool started_ = false, stopped_ = false, monotonic_ = true, on_grid_ = true, echo_ok_ = true;
  std::int64_t reads_ = 0, writes_ = 0, last_k_ = -1;
  std::int64_t allocations_at_first_read_ = 0, allocations_at_last_write_ = 0;
};

void expect_ordered(const TimingStats& s, const char* what) {
  EXPECT_LE(s.min_us, s.median_us) << what;
  EXPECT_LE(s.median_us, s.p99_us) << what;
  EXPECT_LE(s.p99_us, s.max_us) << what;
  EXPECT_LE(s.min_us, s.mean_us) << what;
  EXPECT_LE(s.mean_us, s.max_us) << what;
  EXPECT_GE(s.min_us, 0.0) << what;
}

TEST(LoopRunner, TenKilohertzForHalfASecond) {
  LoopConfig c;
  c.rate_hz = 10000.0;
  c.duration_s = 0.5;
  c.realtime_priority = 0;  // a test should not take the CPU from others
  c.lock_memory = false;
  c.print_warnings = false;
  LoopRunner runner;
  runner.configure(c);
  EchoController ctrl(1e-4);
  RecordingPort io;
  const LoopReport r = runner.run(ctrl, io);

  EXPECT_TRUE(io.started_);
  EXPECT_TRUE(io.stopped_);
  EXPECT_EQ(r.cycles_planned, 5000);
  // every deadline is either run or skipped: the last cycle index is planned − 1
  EXPECT_EQ(r.cycles_run + r.missed_cycles, r.cycles_planned);
  EXPECT_EQ(io.reads_, r.cycles_run);
  EXPECT_EQ(io.writes_, r.cycles_run);
  EXPECT_EQ(ctrl.steps_, r.cycles_run);
  // the last cycle run is the last planned one unless a preemption near the end made the loop
  // skip the remaining deadlines
  EXPECT_LE(io.last_k_, r.cycles_planned - 1);
  if (r.missed_cycles == 0) {
    EXPECT_EQ(io.last_k_, r.cycles_planned - 1);
  }
  EXPECT_TRUE(io.monotonic_);
  EXPECT_TRUE(io.on_grid_);
  EXPECT_TRUE(io.echo_ok_);
  // overruns reported to the controller one for one
  EXPECT_EQ(ctrl.overruns_, r.overruns);
  EXPECT_EQ(r.overruns > 0, r.trip_reason == TripReason::kMissedDeadline);
  EXPECT_LE(r.overruns, r.compute_overruns + r.late_wakeups);
  // nothing allocated between the first read and the last write (the loop's own code, the
  // controller and the port; the main thread is blocked in join meanwhile)
  EXPECT_EQ(io.allocations_at_last_write_ - io.allocations_at_first_read_, 0);

  EXPECT_EQ(r.compute.samples, r.cycles_run);
  EXPECT_EQ(r.wakeup_latency.samples, r.cycles_run);
  EXPECT_EQ(r.period.samples, r.cycles_run - 1);
  expect_ordered(r.compute, "compute");
  expect_ordered(r.wakeup_latency, "wakeup_latency");
  expect_ordered(r.period, "period");
  // wall time: the run takes at least the 0.5 s it is paced for (minus one period at the end)
  EXPECT_GE(r.wall_time_s, 0.5 - 2e-4);
  // the median period is the period unless the machine is very loaded; allow a lot
  EXPECT_NEAR(r.period.median_us, 100.0, 50.0);
  EXPECT_FALSE(r.realtime_scheduling);

  const Json j = to_json(r);
  for (const char* key :
       {"rate_hz", "cycles_run", "overruns", "missed_cycles", "compute", "wakeup_latency", "period",
        "realtime_scheduling", "memory_locked", "trip_reason", "warnings"})
    EXPECT_TRUE(j.contains(key)) << key;
  for (const char* key : {"min_us", "median_us", "p99_us", "max_us", "mean_us", "samples"})
    EXPECT_TRUE(j["wakeup_latency"].contains(key)) << key;
  EXPECT_EQ(j["cycles_run"].get<std::int64_t>(), r.cycles_run);
}

TEST(LoopRunner, ASlowCycleIsAnOverrunThatTripsTheController) {
  // 1 kHz; cycle 20 busy-waits 3.5 ms > 1 ms: a compute overrun whatever the load, the
  // controller trips (missed deadline) and the 3 deadlines that passed meanwhile are skipped.
  LoopConfig c;
  c.rate_hz = 1000.0;
  c.duration_s = 0.05;
  c.realtime_priority = 0;
  c.lock_memory = false;
  c.print_warnings = false;
  LoopRunner runner;
  runner.configure(c);
  EchoController ctrl(1e-3);
  ctrl.slow_down(20, std::chrono::microseconds(3500));
  RecordingPort io;
  const LoopReport r = runner.run(ctrl, io);
  EXPECT_GE(r.compute_overruns, 1);
  EXPECT_GE(r.overruns, 1);
  EXPECT_EQ(ctrl.overruns_, r.overruns);
  EXPECT_EQ(r.trip_reason, TripReason::kMissedDeadline);
  EXPECT_GE(r.missed_cycles, 2);  // ≥ 3 − 1 (the latest passed deadline runs at once)
  EXPECT_EQ(r.cycles_run + r.missed_cycles, r.cycles_planned);
  EXPECT_GE(r.tripped_cycles, 1);
  // the trip shows at the latest in the cycle after the slow one (earlier if a loaded machine
  // made an earlier cycle late)
  EXPECT_GE(r.first_trip_cycle, 0);
  EXPECT_LE(r.first_trip_cycle, 20 + 1 + r.missed_cycles);
  EXPECT_GE(r.compute.max_us, 3500.0);
  EXPECT_TRUE(io.monotonic_);
}

TEST(LoopRunner, OverrunsCanBeCountedWithoutTripping) {
  LoopConfig c;
  c.rate_hz = 1000.0;
  c.duration_s = 0.03;
  c.realtime_priority = 0;
  c.lock_memory = false;
  c.print_warnings = false;
  c.trip_on_overrun = false;
  LoopRunner runner;
  runner.configure(c);
  EchoController ctrl(1e-3);
  ctrl.slow_down(10, std::chrono::microseconds(2500));
  RecordingPort io;
  const LoopReport r = runner.run(ctrl, io);
  EXPECT_GE(r.overruns, 1);
  EXPECT_EQ(ctrl.overruns_, 0);
  EXPECT_EQ(r.trip_reason, TripReason::kNone);
  EXPECT_EQ(r.tripped_cycles, 0);
  EXPECT_FALSE(to_json(r)["trip_on_overrun"].get<bool>());
}

TEST(LoopRunner, StopOnTrip) {
  LoopConfig c;
  c.rate_hz = 2000.0;
  c.duration_s = 1.0;
  c.realtime_priority = 0;
  c.lock_memory = false;
  c.stop_on_trip = true;
  c.print_warnings = false;
  LoopRunner runner;
  runner.configure(c);
  EchoController ctrl(5e-4);
  RecordingPort io;
  io.value_ = 11.0;  // beyond the default 10 V limit: trips at cycle 0
  const LoopReport r = runner.run(ctrl, io);
  EXPECT_EQ(r.cycles_run, 1);
  EXPECT_EQ(r.trip_reason, TripReason::kOutOfRange);
  EXPECT_EQ(r.first_trip_cycle, 0);
  EXPECT_EQ(r.tripped_cycles, 1);
}

TEST(LoopRunner, FreeRunningRunsEveryCycleWithoutWakeupStatistics) {
  LoopConfig c;
  c.rate_hz = 20000.0;
  c.duration_s = 1.0;  // 20000 cycles, run back to back (a few ms)
  c.pacing = Pacing::kFreeRunning;
  c.print_warnings = false;
  LoopRunner runner;
  runner.configure(c);
  EchoController ctrl(5e-5);
  RecordingPort io;
  const LoopReport r = runner.run(ctrl, io);
  EXPECT_EQ(r.cycles_run, 20000);
  EXPECT_EQ(r.missed_cycles, 0);
  EXPECT_EQ(r.overruns, 0);  // free running never reports an overrun
  EXPECT_EQ(r.wakeup_latency.samples, 0);
  EXPECT_EQ(r.compute.samples, 20000);
  expect_ordered(r.compute, "compute");
  EXPECT_TRUE(io.on_grid_);
  EXPECT_LT(r.wall_time_s, 1.0);  // faster than real time
}

TEST(LoopRunner, RequestStopEndsTheRun) {
  LoopConfig c;
  c.rate_hz = 1000.0;
  c.duration_s = 60.0;
  c.realtime_priority = 0;
  c.lock_memory = false;
  c.print_warnings = false;
  LoopRunner runner;
  runner.configure(c);
  EchoController ctrl(1e-3);
  RecordingPort io;
  std::thread stopper([&runner] {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    runner.request_stop();
  });
  const LoopReport r = runner.run(ctrl, io);
  stopper.join();
  EXPECT_LT(r.cycles_run, 60000);
  EXPECT_GT(r.cycles_run, 0);
  EXPECT_LT(r.wall_time_s, 30.0);
}

TEST(LoopRunner, RealTimeRequestsFallBackOrSucceedAndSayWhich) {
  // Ask for SCHED_FIFO and locked memory for 20 ms: either granted (and reported) or refused
  // with a warning each — never an exception.
  LoopConfig c;
  c.rate_hz = 1000.0;
  c.duration_s = 0.02;
  c.realtime_priority = 10;
  c.lock_memory = true;
  c.print_warnings = false;
  LoopRunner runner;
  runner.configure(c);
  EchoController ctrl(1e-3);
  RecordingPort io;
  const LoopReport r = runner.run(ctrl, io);
  EXPECT_EQ(r.cycles_run + r.missed_cycles, 20);
  const std::size_t refusals = (r.realtime_scheduling ? 0u : 1u) + (r.memory_locked ? 0u : 1u);
  EXPECT_EQ(r.warnings.size(), refusals);
  if (r.realtime_scheduling) {
    EXPECT_EQ(r.priority, 10);
  }
}

TEST(LoopRunner, WarnsWhenTheControllerWasDiscretizedForAnotherRate) {
  LoopConfig c;
  c.rate_hz = 1000.0;
  c.duration_s = 0.005;
  c.pacing = Pacing::kFreeRunning;
  c.print_warnings = false;
  LoopRunner runner;
  runner.configure(c);
  EchoController ctrl(1e-4);  // 10 kHz controller in a 1 kHz loop
  RecordingPort io;
  const LoopReport r = runner.run(ctrl, io);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("Ts"), std::string::npos);
}

TEST(LoopRunner, ConfigureValidates) {
  LoopRunner runner;
  LoopConfig c;
  c.rate_hz = 0.5;
  EXPECT_THROW(runner.configure(c), InvalidInput);
  c = {};
  c.duration_s = -1;
  EXPECT_THROW(runner.configure(c), InvalidInput);
  c = {};
  c.duration_s = 1e-9;  // rounds to 0 cycles
  EXPECT_THROW(runner.configure(c), InvalidInput);
  c = {};
  c.realtime_priority = 100;
  EXPECT_THROW(runner.configure(c), InvalidInput);
  c = {};
  c.rate_hz = std::nan("");
  EXPECT_THROW(runner.configure(c), InvalidInput);
  EchoController ctrl(1e-4);
  RecordingPort io;
  LoopRunner unconfigured;
  EXPECT_THROW(unconfigured.run(ctrl, io), InvalidInput);
}

}  // namespace
}  // namespace maglev::rt
