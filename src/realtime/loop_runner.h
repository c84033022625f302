#pragma once
/// @file A fixed-rate control loop: a thread that wakes at absolute deadlines
/// t_k = t_0 + k·Ts (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME): no drift from accumulated
/// relative sleeps), runs sensor → controller.step → actuator through an IoPort, and measures its
/// own timing as ros2_control's and LinuxCNC's latency tests do: per-cycle compute time, wake-up
/// latency (jitter) with min/median/p99/max, and overruns.
///
/// Real-time set-up, done once before the first cycle and never in the loop: mlockall(MCL_CURRENT |
/// MCL_FUTURE) so no page fault stalls a cycle, and SCHED_FIFO at the configured priority for the
/// loop thread. Either may be refused (no CAP_SYS_NICE / CAP_IPC_LOCK, RLIMIT_RTPRIO = 0): the
/// runner then falls back to a normal thread / unlocked memory, prints one warning per refusal on
/// stderr and records it in the report.
///
/// Overruns: a cycle whose compute time exceeds the period, or whose wake-up comes after the
/// NEXT deadline, is an overrun: the runner calls controller.report_overrun() (which trips and
/// latches, safety.h) and counts it. Deadlines that have already passed when a cycle ends are
/// skipped, not run back to back (counted as missed_cycles): the cycle index k, hence the nominal
/// time k·Ts given to the IoPort, stays on the grid.
///
/// The loop allocates nothing: per-cycle samples go into buffers sized at configure().
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "core/json_io.h"
#include "realtime/controller.h"

namespace maglev::rt {

/// The loop's view of the machine (sensors, reference generator, actuators). The first
/// implementation is the simulated manipulator (sim); a hardware port would wrap the ADC/DAC.
/// All calls come from the loop thread, in the order start, (read, write)*, stop.
class IoPort {
 public:
  virtual ~IoPort() = default;
  /// Before the first cycle (outside the timed region): Ts is the loop's period.
  virtual void start(double Ts) noexcept { (void)Ts; }
  /// Sensor and reference for cycle k at nominal time t = k·Ts (s since the loop started):
  /// measurement y in volts (controller.h), reference in SI units. k may skip values after an
  /// overrun (the plant should then advance over the whole gap with the last command held).
  virtual void read(std::int64_t k, double t, AxisVector& y, Reference& ref) noexcept = 0;
  /// Actuator: the command u (V) computed in cycle k. (Computation delay: see delay_line.h.)
  virtual void write(std::int64_t k, double t, const AxisVector& u) noexcept = 0;
  /// After the last cycle (outside the timed region).
  virtual void stop() noexcept {}
};

/// kRealTime sleeps to each absolute deadline; kFreeRunning runs the cycles back to back (for
/// simulations faster than real time and for measuring compute time alone; no wake-up stats).
enum class Pacing : std::uint8_t { kRealTime, kFreeRunning };

struct LoopConfig {
  double rate_hz = 10000.0;  ///< 1 Hz … 100 kHz (the manipulator uses 1–20 kHz, SYSTEM.md)
  double duration_s = 1.0;   ///< cycles = round(duration_s·rate_hz) ≥ 1
  Pacing pacing = Pacing::kRealTime;
  int realtime_priority = 80;  ///< SCHED_FIFO priority 1…99; 0 = do not ask for real-time
  bool lock_memory = true;     ///< mlockall when permitted
  int cpu = -1;                ///< pin the loop thread to this CPU (≥ 0), −1 = no affinity
  bool stop_on_trip = false;   ///< end the run at the first cycle the controller reports kTripped
  /// Report each overrun to controller.report_overrun() (which trips it). false only counts them:
  /// for measuring timing on a machine that is not real-time capable, never on the machine.
  bool trip_on_overrun = true;
  bool print_warnings = true;  ///< print fall-back warnings on stderr (always kept in the report)
  /// Per-cycle samples kept for the percentiles (min/max/mean/overruns count every cycle).
  std::int64_t max_recorded_cycles = 4'000'000;
  /// Time from run() to the first deadline, s (thread start-up, prefaulting).
  double start_delay_s = 2e-3;
  /// Checked before every cycle like request_stop(): a flag a signal handler can raise before or
  /// during run() (Ctrl-C). Null: none. The pointee must outlive run().
  const std::atomic<bool>* external_stop = nullptr;
};

/// Summary of a set of durations in microseconds.
struct TimingStats {
  std::int64_t samples = 0;
  double min_us = 0.0;
  double median_us = 0.0;
  double p99_us = 0.0;
  double max_us = 0.0;
  double mean_us = 0.0;
};

struct LoopReport {
  double rate_hz = 0.0;
  double period_s = 0.0;
  Pacing pacing = Pacing::kRealTime;
  std::int64_t cycles_planned = 0;  ///< round(duration·rate)
  std::int64_t cycles_run = 0;      ///< cycles executed
  bool interrupted = false;         ///< ended early by request_stop() or LoopConfig::external_stop
  std::int64_t missed_cycles = 0;   ///< deadlines skipped after overruns
  std::int64_t overruns = 0;        ///< cycles reported to the controller
  std::int64_t compute_overruns = 0;           ///< compute time > period
  std::int64_t late_wakeups = 0;               ///< woke after the next deadline
  bool trip_on_overrun = true;                 ///< LoopConfig::trip_on_overrun of the run
  std::int64_t tripped_cycles = 0;             ///< cycles whose step returned kTripped
  TripReason trip_reason = TripReason::kNone;  ///< controller.trip_reason() at the end
  std::int64_t first_trip_cycle = -1;
  TimingStats compute;               ///< wake-up → after write (read + step + write)
  TimingStats wakeup_latency;        ///< actual wake-up − deadline (≥ 0): the jitter
  TimingStats period;                ///< interval between consecutive wake-ups
  bool realtime_scheduling = false;  ///< SCHED_FIFO obtained
  int priority = 0;
  bool memory_locked = false;
  int cpu = -1;
  double wall_time_s = 0.0;
  std::vector<std::string> warnings;
};

/// The report as JSON (keys as the struct; durations in µs; trip_reason as to_string()).
Json to_json(const LoopReport& report);

class LoopRunner {
 public:
  /// Validates (InvalidInput naming the field) and allocates the sample buffers.
  void configure(const LoopConfig& config);

  /// Runs the loop on a new thread (SCHED_FIFO when permitted) and blocks until it ends: after
  /// cycles_planned deadlines, at request_stop(), or at a trip with stop_on_trip. The controller
  /// must be configured; its sample_time() should equal 1/rate_hz (a warning otherwise).
  LoopReport run(Controller& controller, IoPort& io);

  /// Asks a running loop to end after its current cycle (any thread, async-signal-safe).
  void request_stop() noexcept { stop_.store(true, std::memory_order_relaxed); }

  const LoopConfig& config() const noexcept { return cfg_; }

 private:
  LoopConfig cfg_{};
  std::int64_t cycles_ = 0;
  std::vector<float> compute_ns_, latency_ns_, period_ns_;
  std::atomic<bool> stop_{false};
};

}  // namespace maglev::rt
