#pragma once
/// @file `maglev run`: one controller of the configuration against the simulated machine, in real
/// time, through the fixed-rate loop (realtime/loop_runner.h) — the way it would run on the
/// machine, with the loop's own timing statistics.
///
/// The loop's IoPort is the simulated manipulator (sim/simulated_manipulator.h): read(k) gives
/// the sensor and the reference of sample k, write(k) advances the plant to k + 1 (the simulator
/// models the one sample of computation delay, realtime/delay_line.h). Beside the timing, the
/// port measures the tracking error on the true position (what the PSD would read without its
/// noise) after a transient, as sim::run_closed_loop does for the off-line runs.
#include <atomic>
#include <memory>
#include <string>

#include "core/json_io.h"
#include "experiments/config.h"
#include "realtime/loop_runner.h"
#include "sim/closed_loop.h"
#include "sim/simulated_manipulator.h"

namespace maglev::experiments {

struct RealtimeRunOptions {
  std::string controller;       ///< factory name; empty: [simulate] controller
  double seconds = 5.0;         ///< real time the loop runs, s
  int realtime_priority = 80;   ///< SCHED_FIFO priority (0: normal scheduling)
  bool lock_memory = true;      ///< mlockall when permitted
  int cpu = -1;                 ///< pin the loop thread (−1: no affinity)
  bool trip_on_overrun = true;  ///< false: count overruns without tripping (timing only)
  /// Raised (e.g. by a SIGINT handler) to end the loop after its current cycle; the result then
  /// covers the cycles run and says `interrupted`. Null: none.
  const std::atomic<bool>* stop = nullptr;
};

/// rt::IoPort over the simulated manipulator, accumulating the tracking error of x and y on the
/// true position for t ≥ transient_s. No allocation after construction.
class SimulatedIoPort final : public rt::IoPort {
 public:
  /// `model` (may be null) gives the reference-model trajectory q_m for the error against it.
  /// Once `controller` trips (its command is then the safe zero), the error is no longer
  /// accumulated: the statistics cover [transient_s, trip).
  SimulatedIoPort(sim::SimulatedManipulator& machine, const sim::ModelTrajectorySource* model,
                  const rt::Controller& controller, double transient_s);
  void read(std::int64_t k, double t, rt::AxisVector& y, rt::Reference& ref) noexcept override;
  void write(std::int64_t k, double t, const rt::AxisVector& u) noexcept override;

  sim::ErrorStats vs_path() const noexcept;
  sim::ErrorStats vs_model() const noexcept;  ///< samples = 0 without a model trajectory
  /// Nominal time of the first sample whose command was the safe one; −1 without a trip.
  double trip_time_s() const noexcept { return trip_time_s_; }

 private:
  struct Accumulator {
    double sx = 0, sy = 0, mx = 0, my = 0;
    std::int64_t n = 0;
    void add(double ex, double ey) noexcept;
    sim::ErrorStats stats() const noexcept;
  };
  sim::SimulatedManipulator& machine_;
  const sim::ModelTrajectorySource* model_;
  const rt::Controller& controller_;
  double transient_s_;
  double trip_time_s_ = -1.0;
  bool measuring_ = false;
  rt::AxisVector q_{};  ///< true position of the sample last read
  Accumulator path_, model_err_;
};

struct RealtimeRunResult {
  std::string controller;
  double seconds = 0;
  double transient_s = 0;
  sim::PathSpec path;
  bool disturbance = false;
  rt::LoopReport timing;
  sim::ErrorStats vs_path;
  sim::ErrorStats vs_model;
  bool has_model = false;
  double trip_time_s = -1.0;  ///< the statistics end here when the controller tripped
};

/// Builds the controller (manipulator::make_controller through make_manipulator_controller) and
/// the simulated machine of `config` with [simulate]'s path and disturbance, and runs the loop
/// for `options.seconds` at the controller's sample rate. InvalidInput on a bad option or
/// configuration; NoSolution when a synthesis has none.
RealtimeRunResult run_realtime(const Configuration& config, const RealtimeRunOptions& options);

/// {"controller", "seconds", "path", "disturbance", "timing": to_json(LoopReport),
///  "tracking": {"transient_s", "samples", "rms_um": {"ex","ey"}, "max_abs_um": {...},
///  "rms_um_vs_model": {...} (MR-H∞ only)}}. A measure of no sample (a trip before the
/// transient ended) is null on both axes, and so are the fields of a timing statistic of no
/// sample: never a 0 that reads as perfect.
Json to_json(const RealtimeRunResult& result);

/// One human line for stderr when the controller tripped: the reason, the cycle, how much was
/// measured, and what to try. Empty without a trip.
std::string trip_summary(const RealtimeRunResult& result);

}  // namespace maglev::experiments
