#pragma once
/// @file The design model of PAPER eq. 1 with the amplifier and sensor split of the project's
/// defaults (K_a = 0.08 A/V; K_s = 1e4 V/m on x, y, z and 525 V/rad on ψ, φ, θ, so that
/// K_a·K_s = 800 on x, y — SYSTEM.md's geometric middle — and 42 on θ), for the sim tests and
/// bench_sim.
/// C_M's lost φ entry is taken as 2.5 (ψ's), as manipulator/config.h does.
#include "sim/true_plant.h"
#include "test_support/local_pid.h"

namespace maglev::sim::testing {

inline DesignModel paper_model() {
  const double a1[6] = {-6.4, -5.1, 2.6, 2.5, 2.5, -3.3};
  const double a0[6] = {-523.0, -534.5, 1183.8, 539.3, 548.5, -366.8};
  const double b[6] = {2.2, 2.1, 5.1, 84.2, 79.3, 22.2};
  const double ks[6] = {1e4, 1e4, 1e4, 525.0, 525.0, 525.0};
  DesignModel m;
  for (int i = 0; i < 6; ++i) m[static_cast<std::size_t>(i)] = {a1[i], a0[i], b[i], 0.08, ks[i]};
  return m;
}

inline std::array<double, rt::kAxes> sensor_gains(const DesignModel& m) {
  std::array<double, rt::kAxes> ks{};
  for (std::size_t i = 0; i < rt::kAxes; ++i) ks[i] = m[i].ks;
  return ks;
}

/// Table 1 on x, y, θ (derivative filtered at 2 kHz); light PID on the levitation axes.
inline LocalPid table1_pid(const DesignModel& m, double Ts) {
  const double tau = 1.0 / (2.0 * 3.141592653589793 * 2000.0);
  std::array<LocalPidAxis, rt::kAxes> ax{};
  ax[0] = {5.0, 100.0, 0.04, tau};
  ax[1] = {5.0, 100.0, 0.04, tau};
  ax[2] = {1.0, 10.0, 0.01, tau};
  ax[3] = {1.0, 10.0, 0.01, tau};
  ax[4] = {1.0, 10.0, 0.01, tau};
  ax[5] = {6.8, 100.0, 0.055, tau};
  return LocalPid(ax, sensor_gains(m), Ts);
}

/// A [sim] with everything the design model leaves out switched off.
inline SimConfig ideal_sim() {
  SimConfig c;
  c.stiffness_error = 0;
  c.damping_error = 0;
  c.force_gain_error = 0;
  c.cross_coupling = 0;
  c.gap_force_exponent = 0;
  c.sensor_noise_m = 0;
  c.sensor_noise_rad = 0;
  c.adc_bits = 0;
  c.command_limit_v = 1000;
  return c;
}

}  // namespace maglev::sim::testing
