#include "experiments/matrix.h"

#include <chrono>
#include <cmath>
#include <exception>
#include <mutex>
#include <numbers>
#include <thread>

#include "core/errors.h"
#include "sim/random.h"

namespace maglev::experiments {

std::vector<RunCase> paper_matrix(const ExperimentConfig& e) {
  std::vector<RunCase> cases;
  std::vector<bool> dist;
  if (e.disturbance != "on") dist.push_back(false);
  if (e.disturbance != "off") dist.push_back(true);
  for (std::size_t w = 0; w < e.omega_over_pi.size(); ++w)
    for (bool d : dist)
      for (const auto& c : e.controllers) {
        RunCase r;
        r.controller = c;
        r.omega_rad_s = e.omega_over_pi[w] * std::numbers::pi;
        r.disturbance = d;
        r.omega_index = static_cast<int>(w);
        cases.push_back(r);
      }
  return cases;
}

std::vector<RunCase> sweep_matrix(const ExperimentConfig& e) {
  ExperimentConfig base = e;
  base.controllers = e.sweep_controllers;
  const std::vector<RunCase> one = paper_matrix(base);
  std::vector<RunCase> cases;
  int point = 0;
  for (double g : e.sweep_ka_ks)
    for (double d : e.sweep_model_error) {
      for (RunCase r : one) {
        r.ka_ks_xy = g;
        r.model_error = d;
        r.sweep_point = point;
        cases.push_back(r);
      }
      ++point;
    }
  return cases;
}

std::uint64_t scenario_seed(std::uint64_t master, const RunCase& r) {
  const std::uint64_t index = static_cast<std::uint64_t>(r.omega_index) * 2 +
                              (r.disturbance ? 1 : 0) +
                              1000 * static_cast<std::uint64_t>(r.sweep_point + 1);
  return sim::derive_seed(master, index);
}

double run_duration(const ExperimentConfig& e, double omega) {
  return e.transient_s + e.periods * 2.0 * std::numbers::pi / omega;
}

Configuration configuration_for(const Configuration& base, const RunCase& r) {
  Configuration c = base;
  if (!std::isnan(r.ka_ks_xy)) {
    for (int axis : {rt::kX, rt::kY}) {
      auto& a = c.model.axes[static_cast<std::size_t>(axis)];
      a.k_a = r.ka_ks_xy / a.k_s;
    }
  }
  if (!std::isnan(r.model_error)) {
    c.sim.stiffness_error = r.model_error;
    c.sim.damping_error = r.model_error;
    c.sim.force_gain_error = -r.model_error;
  }
  return c;
}

MatrixResult run_matrix(const Configuration& config, const std::vector<RunCase>& cases,
                        const ControllerFactory& factory, const MatrixControl& control) {
  MatrixResult out;
  out.runs.resize(cases.size());
  const auto t0 = std::chrono::steady_clock::now();
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex mu;
  int done = 0;
  const int total = static_cast<int>(cases.size());

  auto worker = [&]() {
    for (;;) {
      if (failed.load() || (control.stop != nullptr && control.stop->load())) return;
      const std::size_t i = next.fetch_add(1);
      if (i >= cases.size()) return;
      try {
        const RunCase& rc = cases[i];
        const Configuration c = configuration_for(config, rc);
        RunController built = factory(rc.controller, c.model, c.controller);
        const double Ts = c.controller.sample_time();
        sim::SimulatedManipulator machine(design_model(c.model), c.sim, c.disturbance, Ts);
        sim::RunSpec spec;
        spec.path.kind = sim::PathKind::kCircle;
        spec.path.radius_m = c.experiment.radius_m;
        spec.path.omega_rad_s = rc.omega_rad_s;
        spec.path.ramp_s = c.experiment.ramp_s;
        spec.duration_s = run_duration(c.experiment, rc.omega_rad_s);
        spec.transient_s = c.experiment.transient_s;
        spec.disturbance = rc.disturbance;
        spec.seed = scenario_seed(c.sim.seed, rc);
        spec.record_every = c.experiment.record_every;
        RunOutcome& o = out.runs[i];
        o.run = rc;
        o.seed = spec.seed;
        o.duration_s = spec.duration_s;
        o.measured_from_s = spec.transient_s;
        o.has_model = built.model != nullptr;
        o.result = sim::run_closed_loop(*built.controller, machine, spec, built.model.get(),
                                        {control.stop, control.steps_done});
        std::lock_guard<std::mutex> lock(mu);
        ++done;
        if (control.on_run_done && !o.result.stopped) control.on_run_done(o, done, total);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (!error) error = std::current_exception();
        failed = true;
        return;
      }
    }
  };
  const int n = std::max(1, std::min<int>(config.experiment.workers, total));
  std::vector<std::thread> pool;
  for (int k = 1; k < n; ++k) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (const auto& o : out.runs) {
    out.steps += o.result.steps;
    out.run_seconds += o.result.wall_s;
    if (o.result.stopped) out.stopped = true;
  }
  if (done < total) out.stopped = true;
  return out;
}

}  // namespace maglev::experiments
