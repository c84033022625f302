#include "sim/config.h"

#include "core/errors.h"
#include "sim/toml_section.h"

namespace maglev::sim {

SimConfig read_sim_config(const toml::table* section, const std::string& where) {
  SimConfig c;
  TomlSection s(section, "sim", where);
  long long seed = static_cast<long long>(c.seed);
  s.integer("seed", seed, 0, (1LL << 62));
  c.seed = static_cast<std::uint64_t>(seed);
  s.integer("substeps", c.substeps, 1, 64);
  s.number("stiffness_error", c.stiffness_error, -0.5, 0.5);
  s.number("damping_error", c.damping_error, -0.9, 2.0);
  s.number("force_gain_error", c.force_gain_error, -0.5, 0.5);
  s.number("cross_coupling", c.cross_coupling, -0.1, 0.1);
  s.number("amplifier_bandwidth_hz", c.amplifier_bandwidth_hz, 100.0, 1.0e6);
  s.number("command_limit_v", c.command_limit_v, 0.1, 1000.0);
  s.number("gap_nominal_m", c.gap_nominal_m, 1.5e-3, 0.1);
  s.number("gap_force_exponent", c.gap_force_exponent, 0.0, 6.0);
  s.number("lever_arm_m", c.lever_arm_m, 1.0e-3, 1.0);
  s.number("sensor_noise_m", c.sensor_noise_m, 0.0, 10.0e-6);
  s.number("sensor_noise_rad", c.sensor_noise_rad, 0.0, 1.0e-3);
  s.integer("adc_bits", c.adc_bits, 0, 32);
  s.number("adc_full_scale_v", c.adc_full_scale_v, 0.1, 1000.0);
  s.finish();
  return c;
}

DisturbanceConfig read_disturbance_config(const toml::table* section, const std::string& where) {
  DisturbanceConfig c;
  TomlSection s(section, "disturbance", where);
  s.integer("strings", c.strings, 1, 16);
  s.number("ring_radius_m", c.ring_radius_m, 1.0e-3, 1.0);
  s.number("anchor_radius_m", c.anchor_radius_m, 0.0, 10.0);
  s.number("anchor_height_m", c.anchor_height_m, 0.0, 10.0);
  s.number("stiffness_n_per_m", c.stiffness_n_per_m, 0.0, 1.0e4);
  s.number("damping_ns_per_m", c.damping_ns_per_m, 0.0, 1.0e3);
  s.number("pretension_m", c.pretension_m, -0.01, 0.01);
  s.number("stiffness_variation", c.stiffness_variation, 0.0, 0.9);
  s.number("stiffness_correlation_s", c.stiffness_correlation_s, 1.0e-4, 100.0);
  s.number("rest_length_variation_m", c.rest_length_variation_m, 0.0, 0.01);
  s.number("rest_length_correlation_s", c.rest_length_correlation_s, 1.0e-4, 100.0);
  s.number("mass_kg", c.mass_kg, 1.0e-3, 1.0e3);
  s.number("inertia_kgm2", c.inertia_kgm2, 1.0e-7, 1.0e3);
  s.finish();
  // Anchor and attachment must not coincide (a string of zero length has no direction).
  const double dr = c.anchor_radius_m - c.ring_radius_m;
  if (dr * dr + c.anchor_height_m * c.anchor_height_m < 1.0e-6)
    throw InvalidInput(
        "strings shorter than 1 mm (anchor at the ring), disturbance.anchor_radius_m in " + where);
  return c;
}

toml::table to_toml(const SimConfig& c) {
  return toml::table{
      {"seed", static_cast<std::int64_t>(c.seed)},
      {"substeps", c.substeps},
      {"stiffness_error", c.stiffness_error},
      {"damping_error", c.damping_error},
      {"force_gain_error", c.force_gain_error},
      {"cross_coupling", c.cross_coupling},
      {"amplifier_bandwidth_hz", c.amplifier_bandwidth_hz},
      {"command_limit_v", c.command_limit_v},
      {"gap_nominal_m", c.gap_nominal_m},
      {"gap_force_exponent", c.gap_force_exponent},
      {"lever_arm_m", c.lever_arm_m},
      {"sensor_noise_m", c.sensor_noise_m},
      {"sensor_noise_rad", c.sensor_noise_rad},
      {"adc_bits", c.adc_bits},
      {"adc_full_scale_v", c.adc_full_scale_v},
  };
}

toml::table to_toml(const DisturbanceConfig& c) {
  return toml::table{
      {"strings", c.strings},
      {"ring_radius_m", c.ring_radius_m},
      {"anchor_radius_m", c.anchor_radius_m},
      {"anchor_height_m", c.anchor_height_m},
      {"stiffness_n_per_m", c.stiffness_n_per_m},
      {"damping_ns_per_m", c.damping_ns_per_m},
      {"pretension_m", c.pretension_m},
      {"stiffness_variation", c.stiffness_variation},
      {"stiffness_correlation_s", c.stiffness_correlation_s},
      {"rest_length_variation_m", c.rest_length_variation_m},
      {"rest_length_correlation_s", c.rest_length_correlation_s},
      {"mass_kg", c.mass_kg},
      {"inertia_kgm2", c.inertia_kgm2},
  };
}

}  // namespace maglev::sim
