#pragma once
/// @file The whole configuration of `maglev reproduce` and `maglev simulate`: manipulator's
/// [model] and [controller] (manipulator/config.h), the simulated machine's [sim] and
/// [disturbance] (sim/config.h), and this layer's [experiment] (the paper's matrix, the sweep)
/// and [simulate] (one run). Plain structs with defaults, read and written by their key tables
/// (core/toml_config.h). The shipped default configuration, config/default.toml, is the
/// documented text of those tables (documented_configuration; a test checks the two agree).
/// Reading refuses an unknown section or key, a wrong type and an out-of-range value with
/// InvalidInput "what, section.key in file" (exit 2).
#include <string>
#include <vector>

#include "manipulator/config.h"
#include "sim/config.h"
#include "sim/path.h"
#include "sim/true_plant.h"

namespace maglev::experiments {

/// [experiment]: the paper's matrix (PAPER section 4) and the sensitivity sweep.
struct ExperimentConfig {
  /// Controllers of the matrix, kind names of manipulator/controller_kinds.h.
  std::vector<std::string> controllers = {"pid", "mrhinf", "mrhinf_preshaped", "mrhinf_synth"};
  /// Circle speeds as multiples of π rad/s: π/2, π, 2π, 4π (PAPER section 4).
  std::vector<double> omega_over_pi = {0.5, 1.0, 2.0, 4.0};
  double radius_m = 0.3e-3;  ///< PAPER section 4
  /// "off", "on" or "both": runs without and/or with the string disturbance.
  std::string disturbance = "both";
  /// Radius blend-in at the start (sim/path.h) and the start-up transient left out of the
  /// statistics; then `periods` whole circle periods are measured.
  double ramp_s = 0.25;
  double transient_s = 1.0;
  int periods = 3;
  int record_every = 10;  ///< CSV rows: every N-th sample (1 kHz at 10 kHz)
  int workers = 2;        ///< threads for the runs (results do not depend on it)
  bool figures = true;
  // Sensitivity sweep (`maglev reproduce --sweep`): K_a·K_s on x and y (K_s kept, K_a changed)
  // × the true plant's deviation d (stiffness_error = damping_error = d, force_gain_error = −d).
  std::vector<double> sweep_ka_ks = {400.0, 800.0, 1600.0};
  std::vector<double> sweep_model_error = {0.0, 0.1, 0.2};
  std::vector<std::string> sweep_controllers = {"pid", "mrhinf", "mrhinf_preshaped"};
};

/// [simulate]: the one run of `maglev simulate`.
struct SimulateConfig {
  std::string controller = "mrhinf_preshaped";
  std::string path = "circle";  ///< circle | step | hold
  double omega_rad_s = 3.141592653589793;
  double radius_m = 0.3e-3;
  double ramp_s = 0.25;
  std::string step_axis = "x";  ///< x y z psi phi theta
  double step_m = 0.1e-3;       ///< step size (m or rad)
  double duration_s = 3.0;
  double transient_s = 1.0;
  bool disturbance = false;
  int record_every = 10;
};

struct Configuration {
  manipulator::ManipulatorModel model;
  manipulator::ControllerConfig controller;
  sim::SimConfig sim;
  sim::DisturbanceConfig disturbance;
  ExperimentConfig experiment;
  SimulateConfig simulate;
  std::string source = "built-in defaults (= config/default.toml)";
};

/// The key table of the whole file: the sections of every layer (core/toml_config.h).
const config::KeyTable<Configuration>& configuration_keys();

/// The defaults (also what config/default.toml spells out).
Configuration default_configuration();
/// Reads a TOML file; absent keys keep their defaults. InvalidInput naming the key otherwise.
Configuration read_configuration(const std::string& path);
Configuration configuration_from_toml(const toml::table& root, const std::string& source);
/// Every value, all sections (written beside every result as config_used.toml).
toml::table to_toml(const Configuration& c);
std::string to_toml_text(const Configuration& c);
/// The commented TOML text of `c`: every key with its value, unit, allowed values and doc, in
/// the order of the key tables (config/default.toml is this text of the defaults).
std::string documented_configuration(const Configuration& c);

/// The simulator's view of [model]: a1, a0, b, K_a, K_s per axis.
sim::DesignModel design_model(const manipulator::ManipulatorModel& model);
/// The row of the controller kind named `name` (manipulator/controller_kinds.h); InvalidInput
/// naming `where` otherwise.
const manipulator::ControllerKindTraits& controller_kind(const std::string& name,
                                                         const std::string& where);
/// Axis index of "x", "y", "z", "psi", "phi", "theta".
int axis_index(const std::string& name, const std::string& where);

}  // namespace maglev::experiments
