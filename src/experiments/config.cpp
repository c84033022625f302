#include "experiments/config.h"

#include <sstream>
#include <utility>

#include "core/errors.h"
#include "sim/toml_section.h"

namespace maglev::experiments {

namespace {

/// The controller-kind names of manipulator/controller_kinds.h as the reader's list of choices.
template <std::size_t... I>
void controller_names(sim::TomlSection& s, std::string_view key, std::vector<std::string>& out,
                      std::index_sequence<I...>) {
  s.text_list(key, out, {manipulator::kControllerKinds[I].name...});
}
template <std::size_t... I>
void controller_name(sim::TomlSection& s, std::string_view key, std::string& out,
                     std::index_sequence<I...>) {
  s.text(key, out, {manipulator::kControllerKinds[I].name...});
}
constexpr auto kKindIndices = std::make_index_sequence<manipulator::kControllerKindCount>{};

ExperimentConfig read_experiment(const toml::table* t, const std::string& where) {
  ExperimentConfig c;
  sim::TomlSection s(t, "experiment", where);
  controller_names(s, "controllers", c.controllers, kKindIndices);
  s.number_list("omega_over_pi", c.omega_over_pi, 0.01, 100.0, 32);
  s.number("radius_m", c.radius_m, 1e-6, 0.9e-3);
  s.text("disturbance", c.disturbance, {"off", "on", "both"});
  s.number("ramp_s", c.ramp_s, 0.0, 10.0);
  s.number("transient_s", c.transient_s, 0.0, 100.0);
  s.integer("periods", c.periods, 1, 1000);
  s.integer("record_every", c.record_every, 1, 100000);
  s.integer("workers", c.workers, 1, 64);
  s.boolean("figures", c.figures);
  s.number_list("sweep_ka_ks", c.sweep_ka_ks, 1.0, 1e6, 16);
  s.number_list("sweep_model_error", c.sweep_model_error, 0.0, 0.5, 16);
  controller_names(s, "sweep_controllers", c.sweep_controllers, kKindIndices);
  s.finish();
  if (c.transient_s < c.ramp_s)
    throw InvalidInput("transient shorter than the radius ramp, " + s.where("transient_s"));
  return c;
}

SimulateConfig read_simulate(const toml::table* t, const std::string& where) {
  SimulateConfig c;
  sim::TomlSection s(t, "simulate", where);
  controller_name(s, "controller", c.controller, kKindIndices);
  s.text("path", c.path, {"circle", "step", "hold"});
  s.number("omega_rad_s", c.omega_rad_s, 0.0, 1000.0);
  s.number("radius_m", c.radius_m, 0.0, 0.9e-3);
  s.number("ramp_s", c.ramp_s, 0.0, 10.0);
  s.text("step_axis", c.step_axis, {"x", "y", "z", "psi", "phi", "theta"});
  s.number("step_m", c.step_m, -0.9e-3, 0.9e-3);
  s.number("duration_s", c.duration_s, 1e-3, 3600.0);
  s.number("transient_s", c.transient_s, 0.0, 3600.0);
  s.boolean("disturbance", c.disturbance);
  s.integer("record_every", c.record_every, 1, 100000);
  s.finish();
  if (c.transient_s >= c.duration_s)
    throw InvalidInput("transient not shorter than the run, " + s.where("transient_s"));
  return c;
}

toml::array string_array(const std::vector<std::string>& v) {
  toml::array a;
  for (const auto& s : v) a.push_back(s);
  return a;
}
toml::array number_array(const std::vector<double>& v) {
  toml::array a;
  for (double x : v) a.push_back(x);
  return a;
}
}  // namespace

Configuration default_configuration() { return Configuration{}; }

Configuration configuration_from_toml(const toml::table& root, const std::string& source) {
  sim::refuse_unknown_sections(
      root, {"model", "controller", "sim", "disturbance", "experiment", "simulate"}, source);
  Configuration c;
  c.source = source;
  if (const toml::table* t = sim::section_table(root, "model", source))
    manipulator::from_toml(*t, source, c.model);
  if (const toml::table* t = sim::section_table(root, "controller", source))
    manipulator::from_toml(*t, source, c.controller);
  c.sim = sim::read_sim_config(sim::section_table(root, "sim", source), source);
  c.disturbance =
      sim::read_disturbance_config(sim::section_table(root, "disturbance", source), source);
  c.experiment = read_experiment(sim::section_table(root, "experiment", source), source);
  c.simulate = read_simulate(sim::section_table(root, "simulate", source), source);
  // Exactly one sample of computation delay in the loop (realtime/delay_line.h): the simulator
  // models whatever the controller does not.
  c.sim.computation_delay_samples = 1 - c.controller.internal_delay_samples;
  return c;
}

Configuration read_configuration(const std::string& path) {
  return configuration_from_toml(sim::parse_toml_file(path), path);
}

toml::table to_toml(const Configuration& c) {
  toml::table t;
  t.insert("model", manipulator::to_toml(c.model));
  t.insert("controller", manipulator::to_toml(c.controller));
  t.insert("sim", sim::to_toml(c.sim));
  t.insert("disturbance", sim::to_toml(c.disturbance));
  const ExperimentConfig& e = c.experiment;
  t.insert("experiment", toml::table{{"controllers", string_array(e.controllers)},
                                     {"omega_over_pi", number_array(e.omega_over_pi)},
                                     {"radius_m", e.radius_m},
                                     {"disturbance", e.disturbance},
                                     {"ramp_s", e.ramp_s},
                                     {"transient_s", e.transient_s},
                                     {"periods", e.periods},
                                     {"record_every", e.record_every},
                                     {"workers", e.workers},
                                     {"figures", e.figures},
                                     {"sweep_ka_ks", number_array(e.sweep_ka_ks)},
                                     {"sweep_model_error", number_array(e.sweep_model_error)},
                                     {"sweep_controllers", string_array(e.sweep_controllers)}});
  const SimulateConfig& s = c.simulate;
  t.insert("simulate", toml::table{{"controller", s.controller},
                                   {"path", s.path},
                                   {"omega_rad_s", s.omega_rad_s},
                                   {"radius_m", s.radius_m},
                                   {"ramp_s", s.ramp_s},
                                   {"step_axis", s.step_axis},
                                   {"step_m", s.step_m},
                                   {"duration_s", s.duration_s},
                                   {"transient_s", s.transient_s},
                                   {"disturbance", s.disturbance},
                                   {"record_every", s.record_every}});
  return t;
}

std::string to_toml_text(const Configuration& c) {
  std::ostringstream os;
  os << "# The full configuration this run used (every value; source: " << c.source << ").\n"
     << toml::toml_formatter(to_toml(c)) << "\n";
  return os.str();
}

sim::DesignModel design_model(const manipulator::ManipulatorModel& model) {
  sim::DesignModel m;
  for (std::size_t i = 0; i < rt::kAxes; ++i) {
    const auto& a = model.axes[i];
    m[i] = {a.c_m, a.k_m, a.k_f, a.k_a, a.k_s};
  }
  return m;
}

const manipulator::ControllerKindTraits& controller_kind(const std::string& name,
                                                         const std::string& where) {
  if (const manipulator::ControllerKindTraits* k = manipulator::find_controller_kind(name))
    return *k;
  throw InvalidInput("unknown controller \"" + name + "\", " + where);
}

int axis_index(const std::string& name, const std::string& where) {
  for (int i = 0; i < rt::kAxes; ++i)
    if (manipulator::axis_name(i) == name) return i;
  throw InvalidInput("unknown axis \"" + name + "\", " + where);
}

}  // namespace maglev::experiments
