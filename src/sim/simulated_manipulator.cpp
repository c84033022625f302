#include "sim/simulated_manipulator.h"

#include <cmath>

namespace maglev::sim {

SimulatedManipulator::SimulatedManipulator(const DesignModel& model, const SimConfig& sim,
                                           const DisturbanceConfig& disturbance, double Ts)
    : cfg_(sim), plant_(model, sim, Ts), strings_(disturbance, Ts * kIrregularityEvery), Ts_(Ts) {
  for (int i = 0; i < rt::kAxes; ++i) {
    const auto k = static_cast<std::size_t>(i);
    ks_[k] = model[k].ks;
    sigma_[k] = i < 3 ? sim.sensor_noise_m : sim.sensor_noise_rad;
  }
  full_scale_ = sim.adc_full_scale_v;
  lsb_ = sim.adc_bits > 0 ? 2.0 * full_scale_ / std::ldexp(1.0, sim.adc_bits) : 0.0;
}

void SimulatedManipulator::begin(const PathSpec& path, bool disturbance,
                                 std::uint64_t seed) noexcept {
  path_ = path;
  disturbance_ = disturbance;
  noise_rng_.reseed(derive_seed(seed, 1));
  string_rng_.reseed(derive_seed(seed, 2));
  plant_.reset();
  strings_.reset(string_rng_);
  pending_ = {};
  applied_ = {};
  ref_ = {};
  next_k_ = 0;
  phase_k_ = -1;
  cos_step_ = std::cos(path.omega_rad_s * Ts_);
  sin_step_ = std::sin(path.omega_rad_s * Ts_);
}

void SimulatedManipulator::read(std::int64_t k, double t, rt::AxisVector& y,
                                rt::Reference& ref) noexcept {
  while (next_k_ < k) advance_one_sample();  // overrun gap: last command held
  // The six deviates first (the generator is sequential), then the sensor and the ADC over the
  // six axes as straight loops that vectorise (the same operations per axis as one at a time).
  rt::AxisVector noise;
  for (double& w : noise) w = noise_rng_.normal();
  const double* q = plant_.state().data();
  for (std::size_t a = 0; a < rt::kAxes; ++a)
    y[a] = std::clamp(ks_[a] * (q[a] + sigma_[a] * noise[a]), -full_scale_, full_scale_);
  if (lsb_ > 0.0)
    for (std::size_t a = 0; a < rt::kAxes; ++a)
      y[a] = lsb_ * round_half_even(y[a] / lsb_);  // mid-tread ADC
  if (path_.kind == PathKind::kCircle) {
    if (k == phase_k_ + 1 && k % kResync != 0) {
      const double c = cos_wt_ * cos_step_ - sin_wt_ * sin_step_;
      sin_wt_ = sin_wt_ * cos_step_ + cos_wt_ * sin_step_;
      cos_wt_ = c;
    } else {
      cos_wt_ = std::cos(path_.omega_rad_s * t);
      sin_wt_ = std::sin(path_.omega_rad_s * t);
    }
    phase_k_ = k;
    evaluate_path(path_, t, cos_wt_, sin_wt_, ref_);
  } else {
    evaluate_path(path_, t, ref_);
  }
  ref = ref_;
}

void SimulatedManipulator::write(std::int64_t k, double t, const rt::AxisVector& u) noexcept {
  (void)t;
  rt::AxisVector v = u;
  for (double& x : v)
    if (!std::isfinite(x)) x = 0.0;  // a DAC cannot output NaN
  plant_.saturate(v);
  if (cfg_.computation_delay_samples == 1) {
    applied_ = pending_;
    pending_ = v;
  } else {
    applied_ = v;
  }
  if (next_k_ > k) return;  // sample already advanced (a repeated write)
  advance_one_sample();
  // From here on the delayed command is the held one (overrun gaps hold it too).
  if (cfg_.computation_delay_samples == 1) applied_ = pending_;
}

void SimulatedManipulator::advance_one_sample() noexcept {
  const double* x = plant_.state().data();
  plant_.hold_command(applied_);
  for (int s = 0; s < plant_.substeps(); ++s) {
    rt::AxisVector acc{};
    plant_.add_gap_acceleration(acc);
    if (disturbance_) strings_.add_acceleration(x, x + rt::kAxes, acc);
    plant_.advance(acc);
  }
  ++next_k_;
  if (disturbance_ && next_k_ % kIrregularityEvery == 0) strings_.advance(string_rng_);
}

rt::AxisVector SimulatedManipulator::string_force() const noexcept {
  if (!disturbance_) return {};
  const double* x = plant_.state().data();
  return strings_.generalised_force(x, x + rt::kAxes);
}

}  // namespace maglev::sim
