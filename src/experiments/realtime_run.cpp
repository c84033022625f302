#include "experiments/realtime_run.h"

#include <algorithm>
#include <cmath>

#include "core/checks.h"
#include "core/number_text.h"
#include "experiments/matrix.h"
#include "realtime/safety.h"

namespace maglev::experiments {

void SimulatedIoPort::Accumulator::add(double ex, double ey) noexcept {
  sx += ex * ex;
  sy += ey * ey;
  mx = std::max(mx, std::fabs(ex));
  my = std::max(my, std::fabs(ey));
  ++n;
}

sim::ErrorStats SimulatedIoPort::Accumulator::stats() const noexcept {
  sim::ErrorStats s;
  s.samples = n;
  if (n == 0) return s;
  s.rms_x = std::sqrt(sx / static_cast<double>(n));
  s.rms_y = std::sqrt(sy / static_cast<double>(n));
  s.max_x = mx;
  s.max_y = my;
  return s;
}

SimulatedIoPort::SimulatedIoPort(sim::SimulatedManipulator& machine,
                                 const sim::ModelTrajectorySource* model,
                                 const rt::Controller& controller, double transient_s)
    : machine_(machine), model_(model), controller_(controller), transient_s_(transient_s) {}

void SimulatedIoPort::read(std::int64_t k, double t, rt::AxisVector& y,
                           rt::Reference& ref) noexcept {
  machine_.read(k, t, y, ref);
  for (int i = 0; i < rt::kAxes; ++i)
    q_[static_cast<std::size_t>(i)] = machine_.plant().position(i);
  measuring_ = t >= transient_s_ && trip_time_s_ < 0.0;
  if (measuring_) path_.add(ref.position[rt::kX] - q_[rt::kX], ref.position[rt::kY] - q_[rt::kY]);
}

void SimulatedIoPort::write(std::int64_t k, double t, const rt::AxisVector& u) noexcept {
  if (trip_time_s_ < 0.0 && controller_.trip_reason() != rt::TripReason::kNone) {
    // This sample's command is already the safe one. Its position (read above) still came
    // from the law's commands, so it stays in the statistics; later samples do not.
    trip_time_s_ = t;
  }
  if (measuring_ && model_ != nullptr) {
    rt::AxisVector qm{};
    model_->model_position(qm);  // q_m of sample k, aligned with the measurement just read
    model_err_.add(qm[rt::kX] - q_[rt::kX], qm[rt::kY] - q_[rt::kY]);
  }
  machine_.write(k, t, u);
}

sim::ErrorStats SimulatedIoPort::vs_path() const noexcept { return path_.stats(); }
sim::ErrorStats SimulatedIoPort::vs_model() const noexcept { return model_err_.stats(); }

RealtimeRunResult run_realtime(const Configuration& config, const RealtimeRunOptions& options) {
  constexpr const char* kWhere = "run";
  demand(std::isfinite(options.seconds) && options.seconds > 0.0 && options.seconds <= 3600.0,
         kWhere, "--seconds must be within (0, 3600]");
  const SimulateConfig& s = config.simulate;
  RealtimeRunResult out;
  out.controller = options.controller.empty() ? s.controller : options.controller;
  controller_kind(out.controller, "--controller");  // InvalidInput on an unknown name
  out.seconds = options.seconds;
  out.transient_s = std::min(s.transient_s, options.seconds);
  out.path.kind = sim::path_kind_from_string(s.path);
  out.path.radius_m = s.radius_m;
  out.path.omega_rad_s = s.omega_rad_s;
  out.path.ramp_s = s.ramp_s;
  out.path.step_axis = axis_index(s.step_axis, "simulate.step_axis");
  out.path.step_m = s.step_m;
  out.disturbance = s.disturbance;

  RunController built =
      make_manipulator_controller(out.controller, config.model, config.controller);
  const double ts = config.controller.sample_time();
  sim::SimulatedManipulator machine(design_model(config.model), config.sim, config.disturbance, ts);
  machine.begin(out.path, out.disturbance, config.sim.seed);
  built.controller->reset();

  rt::LoopConfig lc;
  lc.rate_hz = 1.0 / ts;
  lc.duration_s = options.seconds;
  lc.realtime_priority = options.realtime_priority;
  lc.lock_memory = options.lock_memory;
  lc.cpu = options.cpu;
  lc.trip_on_overrun = options.trip_on_overrun;
  lc.external_stop = options.stop;
  rt::LoopRunner runner;
  runner.configure(lc);
  SimulatedIoPort port(machine, built.model.get(), *built.controller, out.transient_s);
  out.timing = runner.run(*built.controller, port);
  out.vs_path = port.vs_path();
  out.has_model = built.model != nullptr;
  out.vs_model = port.vs_model();
  out.trip_time_s = port.trip_time_s();
  return out;
}

namespace {

// An error measure in µm, or null for both axes when no sample was measured (a run that tripped
// before the transient ended): 0 would read as perfect tracking.
Json xy_um(const sim::ErrorStats& s, bool rms) {
  if (s.samples == 0) return Json{{"ex", nullptr}, {"ey", nullptr}};
  return rms ? Json{{"ex", s.rms_x * 1e6}, {"ey", s.rms_y * 1e6}}
             : Json{{"ex", s.max_x * 1e6}, {"ey", s.max_y * 1e6}};
}

// A timing statistic of no sample has no minimum, median or maximum: null, not 0.
void null_empty_statistics(Json& timing) {
  for (const char* key : {"compute", "wakeup_latency", "period"}) {
    if (!timing.contains(key)) continue;
    Json& stats = timing[key];
    if (stats.value("samples", std::int64_t{1}) != 0) continue;
    for (auto it = stats.begin(); it != stats.end(); ++it)
      if (it.key() != "samples") it.value() = nullptr;
  }
}

}  // namespace

std::string trip_summary(const RealtimeRunResult& r) {
  const rt::LoopReport& t = r.timing;
  if (t.trip_reason == rt::TripReason::kNone) return "";
  std::string line =
      "run tripped (" + std::string(rt::to_string(t.trip_reason)) + ") at cycle " +
      std::to_string(t.first_trip_cycle) + " of " + std::to_string(t.cycles_planned) +
      " planned, " + std::to_string(t.cycles_run) + " run; " + std::to_string(r.vs_path.samples) +
      " samples measured after the " + significant_text(r.transient_s, 3) + " s transient";
  line += r.vs_path.samples == 0 ? " (the tracking measures are null)" : "";
  if (t.trip_reason == rt::TripReason::kMissedDeadline)
    line +=
        ". Try --tolerate-overruns (timing only, no trip on overruns), a lower "
        "controller.sample_rate_hz, --priority with real-time permission, or --cpu on an "
        "idle core";
  else
    line += ". The controller left its safe range: check the configuration's model and gains";
  return line;
}

Json to_json(const RealtimeRunResult& r) {
  Json tracking{{"transient_s", r.transient_s},
                {"samples", r.vs_path.samples},
                {"rms_um", xy_um(r.vs_path, true)},
                {"max_abs_um", xy_um(r.vs_path, false)}};
  tracking["until_trip"] = r.trip_time_s >= 0.0;
  if (r.trip_time_s >= 0.0) tracking["trip_time_s"] = r.trip_time_s;
  if (r.has_model) tracking["rms_um_vs_model"] = xy_um(r.vs_model, true);
  Json timing = rt::to_json(r.timing);
  null_empty_statistics(timing);
  return Json{{"controller", r.controller},
              {"seconds", r.seconds},
              {"path",
               {{"kind", sim::to_string(r.path.kind)},
                {"radius_m", r.path.radius_m},
                {"omega_rad_s", r.path.omega_rad_s}}},
              {"disturbance", r.disturbance},
              {"timing", std::move(timing)},
              {"tracking", tracking}};
}

}  // namespace maglev::experiments
