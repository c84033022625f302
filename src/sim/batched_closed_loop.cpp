#include "sim/batched_closed_loop.h"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <memory>
#include <mutex>
#include <numbers>
#include <thread>

#include "core/checks.h"
#include "core/errors.h"
#include "sim/detail/batched_state.h"
#include "sim/random.h"
#include "sim/simulated_manipulator.h"

namespace maglev::sim {

using detail::BatchShape;
using detail::BatchState;
using detail::kMaxLanes;

const char* to_string(SimdPath path) noexcept {
  switch (path) {
    case SimdPath::kBaseline:
      return "baseline";
    case SimdPath::kAvx2:
      return "avx2";
    case SimdPath::kAvx512:
      return "avx512";
  }
  return "?";
}

bool simd_path_supported(SimdPath path) noexcept {
  switch (path) {
    case SimdPath::kBaseline:
      return true;
    case SimdPath::kAvx2:
      return __builtin_cpu_supports("avx2");
    case SimdPath::kAvx512:
      return __builtin_cpu_supports("avx512f");
  }
  return false;
}

namespace {
/// The path's kernels over `registers` (1 or 2) registers of lanes.
const detail::BatchKernels& kernels(SimdPath path, int registers) {
  switch (path) {
    case SimdPath::kAvx2:
      return detail::avx2_kernels(registers);
    case SimdPath::kAvx512:
      return detail::avx512_kernels(registers);
    case SimdPath::kBaseline:
      break;
  }
  return detail::baseline_kernels(registers);
}
}  // namespace

int simd_lanes(SimdPath path) noexcept { return kernels(path, 2).lanes; }

SimdPath simd_path_from_environment() {
  const char* env = std::getenv("MAGLEV_SIMD");
  if (env == nullptr || *env == '\0') {
    if (simd_path_supported(SimdPath::kAvx512)) return SimdPath::kAvx512;
    if (simd_path_supported(SimdPath::kAvx2)) return SimdPath::kAvx2;
    return SimdPath::kBaseline;
  }
  for (SimdPath p : {SimdPath::kBaseline, SimdPath::kAvx2, SimdPath::kAvx512}) {
    if (std::strcmp(env, to_string(p)) != 0) continue;
    if (!simd_path_supported(p))
      throw InvalidInput(std::string("this CPU has no ") +
                         (p == SimdPath::kAvx2 ? "AVX2" : "AVX-512F") + " for the forced path " +
                         to_string(p) + ", MAGLEV_SIMD");
    return p;
  }
  throw InvalidInput("unknown path \"" + std::string(env) +
                     "\" (baseline|avx2|avx512), MAGLEV_SIMD");
}

namespace detail {
double ziggurat_rest(BatchState& s, int l, std::uint64_t bits) noexcept {
  RandomStream stream(0);
  std::uint64_t words[4];
  for (int q = 0; q < 4; ++q) words[q] = s.rng[q][l];
  stream.engine().set_state(words);
  const double z = stream.normal_from(bits);
  for (int q = 0; q < 4; ++q) s.rng[q][l] = stream.engine().state()[q];
  return z;
}
}  // namespace detail

namespace {

double sample_time(const BatchedLane& lane) {
  return std::visit([](const auto& l) { return l.ts; }, lane.law);
}

std::int64_t run_steps(const BatchedLane& lane) {
  return static_cast<std::int64_t>(std::llround(lane.spec.duration_s / sample_time(lane)));
}

/// The checks of run_closed_loop, and the batch's own.
void validate(const BatchedLane& lane) {
  const double Ts = sample_time(lane);
  const RunSpec& spec = lane.spec;
  demand(std::isfinite(Ts) && Ts > 0, "run_batched", "sample time must be positive");
  demand(std::isfinite(spec.duration_s) && spec.duration_s > 0, "run_batched",
         "duration must be positive");
  demand(spec.record_every >= 1, "run_batched", "record_every must be ≥ 1");
  const std::int64_t steps = run_steps(lane);
  demand(steps >= 1 && steps <= 2'000'000'000, "run_batched", "duration/Ts out of range");
  demand(lane.sim.computation_delay_samples == 0 || lane.sim.computation_delay_samples == 1,
         "run_batched", "computation delay must be 0 or 1 samples");
  if (const auto* m = std::get_if<rt::SixAxisMrHinfLaw>(&lane.law)) {
    for (const auto& f : m->hinf)
      demand(f.is_siso() && f.nx() <= rt::SisoFilterBank<rt::kAxes>::kMaxStates &&
                 !f.has_output_delay(),
             "run_batched", "H-infinity filters must fit the filter bank");
    for (const auto& e : m->estimator)
      demand(e.kind() == m->estimator[0].kind(), "run_batched",
             "every axis must have the same estimator kind");
  }
}

BatchShape shape_of(const BatchedLane& lane) {
  BatchShape s;
  s.substeps = lane.sim.substeps;
  s.strings = lane.spec.disturbance ? lane.disturbance.strings : 0;
  s.delay = lane.sim.computation_delay_samples == 1;
  s.gap = lane.sim.gap_force_exponent != 0.0;
  s.adc = lane.sim.adc_bits > 0;
  if (const auto* m = std::get_if<rt::SixAxisMrHinfLaw>(&lane.law)) {
    s.law = detail::BatchLaw::kMrHinf;
    switch (m->estimator[0].kind()) {
      case rt::VelocityEstimatorKind::kFilteredDifference:
        s.estimator = detail::BatchEstimator::kFilteredDifference;
        break;
      case rt::VelocityEstimatorKind::kKalman:
        s.estimator = detail::BatchEstimator::kKalman;
        break;
      case rt::VelocityEstimatorKind::kAlphaBeta:
        s.estimator = detail::BatchEstimator::kAlphaBeta;
        break;
    }
    std::size_t n = 0;
    for (const auto& f : m->hinf) n = std::max(n, f.nx());
    s.filter_states = static_cast<int>(n);
  }
  return s;
}

/// A total order on shapes (lanes of one shape end up next to each other).
auto shape_key(const BatchShape& s) {
  return std::make_tuple(static_cast<int>(s.law), static_cast<int>(s.estimator), s.filter_states,
                         s.substeps, s.strings, s.delay, s.gap, s.adc);
}

/// What the driver keeps per slot besides the SoA state.
struct Slot {
  bool active = false;
  std::size_t index = 0;
  const BatchedLane* lane = nullptr;
  RandomStream noise{0}, string_rng{0};
  rt::SafetyMonitor safety;
  PathSpec path{};
  double Ts = 0;
  std::int64_t k = 0, steps = 0;
  int until_record = 1;
  bool disturbance = false;
  bool record_pending = false;
  // The string irregularity (StringDisturbance's reset and advance).
  int strings = 0;
  double xi[StringDisturbance::kMaxStrings] = {}, eta[StringDisturbance::kMaxStrings] = {};
  double k0 = 0, l0 = 0, sig_k = 0, sig_l = 0, rho_k = 0, rho_l = 0;
  double gain_k = 0, gain_l = 0;  ///< √(1 − ρ²) of each
  RunResult result;
};

}  // namespace

namespace {

/// One worker's batch.
class Batch {
 public:
  /// `narrow` and `wide`: the kernels over one and two registers of lanes; a batch takes one of
  /// them when its first lane starts.
  Batch(const detail::BatchKernels& narrow, const detail::BatchKernels& wide)
      : narrow_(narrow), wide_(wide), st_(std::make_unique<BatchState>()) {
    std::memset(static_cast<void*>(st_.get()), 0, sizeof(BatchState));
    st_->zig_x = detail::ziggurat_tables().x;
    st_->zig_f = detail::ziggurat_tables().f;
  }
  int active() const { return active_; }
  bool has_free_slot() const { return active_ < k_->lanes; }
  bool compatible(const BatchShape& s) const { return active_ == 0 || s == st_->shape; }

  /// Starts the run in a free slot; `wide`: the two-register kernels if the batch is empty (the
  /// caller's choice by how many runs of the shape remain; half-empty batches cost as full ones).
  void start(const BatchedLane& lane, std::size_t index, bool wide);
  /// Advances every active lane until one finishes (or the stop flag); returns the finished.
  void run(const BatchedOptions& options, std::vector<Slot*>& finished);
  Slot& slot(int l) { return slots_[static_cast<std::size_t>(l)]; }
  /// Frees a finished slot.
  void release(const Slot* slot);

 private:
  void load_plant(int l, const BatchedLane& lane, const SimulatedManipulator& m);
  void load_strings(int l, const BatchedLane& lane);
  void load_pid(int l, const rt::SixAxisPidLaw& law);
  void load_mrhinf(int l, const rt::SixAxisMrHinfLaw& law);
  void load_path(int l);
  /// The samples every active lane can run before one of them records, advances its strings,
  /// re-synchronises its circle or ends (those happen at a block's edges).
  int block_length() const;
  void start_block();
  void trip(int l, std::int64_t k);
  void advance_strings(int l);
  void record(int l, std::int64_t k, bool force_columns);
  void finish(int l, bool stopped);

  const detail::BatchKernels& narrow_;
  const detail::BatchKernels& wide_;
  const detail::BatchKernels* k_ = &narrow_;
  std::unique_ptr<BatchState> st_;
  Slot slots_[kMaxLanes];
  int active_ = 0;
};

void Batch::load_plant(int l, const BatchedLane& lane, const SimulatedManipulator& m) {
  BatchState& s = *st_;
  const TruePlant& p = m.plant();
  const TruePlant::AxisMaps& mp = p.axis_maps();
  for (int a = 0; a < rt::kAxes; ++a) {
    const auto i = static_cast<std::size_t>(a);
    s.p00[a][l] = mp.p00[i];
    s.p01[a][l] = mp.p01[i];
    s.p10[a][l] = mp.p10[i];
    s.p11[a][l] = mp.p11[i];
    s.psi0[a][l] = mp.psi0[i];
    s.psi1[a][l] = mp.psi1[i];
    s.th0[a][l] = mp.th0[i];
    s.th1[a][l] = mp.th1[i];
    s.ga0[a][l] = mp.ga0[i];
    s.ga1[a][l] = mp.ga1[i];
    for (int c = 0; c < rt::kAxes; ++c) s.force_map[a][c][l] = p.force_map()(a, c);
    s.ka[a][l] = p.amplifier_gain()[i];
    s.force_gain[a][l] = p.force_gain()[i];
    s.gap_scale[a][l] = p.gap_scale()[i];
    s.sensor_gain[a][l] = lane.model[i].ks;
    s.sensor_sigma[a][l] = a < 3 ? lane.sim.sensor_noise_m : lane.sim.sensor_noise_rad;
  }
  for (int t = 0; t < detail::kGapTerms; ++t)
    s.gap_series[t][l] = p.gap_series()[static_cast<std::size_t>(t)];
  s.alpha[l] = p.current_decay();
  s.command_limit[l] = p.command_limit();
  s.full_scale[l] = lane.sim.adc_full_scale_v;
  s.lsb[l] = m.adc_step_v();
}

void Batch::load_strings(int l, const BatchedLane& lane) {
  // StringDisturbance's constructor with the irregularity's step kIrregularityEvery·Ts.
  BatchState& s = *st_;
  Slot& sl = slots_[l];
  const DisturbanceConfig& c = lane.disturbance;
  const double Ts = sl.Ts * SimulatedManipulator::kIrregularityEvery;
  const int n = c.strings;
  sl.strings = n;
  for (int k = 0; k < n; ++k) {
    const double az = 2.0 * std::numbers::pi * k / n;
    s.ring_x[k][l] = c.ring_radius_m * std::cos(az);
    s.ring_y[k][l] = c.ring_radius_m * std::sin(az);
    s.ring_z[k][l] = 0.0;
    s.anchor_x[k][l] = c.anchor_radius_m * std::cos(az);
    s.anchor_y[k][l] = c.anchor_radius_m * std::sin(az);
    s.anchor_z[k][l] = c.anchor_height_m;
  }
  const double dr = c.anchor_radius_m - c.ring_radius_m;
  const double length0 = std::sqrt(dr * dr + c.anchor_height_m * c.anchor_height_m);
  sl.l0 = length0 - c.pretension_m;
  sl.k0 = c.stiffness_n_per_m;
  s.string_c[l] = c.damping_ns_per_m;
  sl.sig_k = c.stiffness_variation;
  sl.sig_l = c.rest_length_variation_m;
  sl.rho_k = std::exp(-Ts / c.stiffness_correlation_s);
  sl.rho_l = std::exp(-Ts / c.rest_length_correlation_s);
  sl.gain_k = std::sqrt(1.0 - sl.rho_k * sl.rho_k);
  sl.gain_l = std::sqrt(1.0 - sl.rho_l * sl.rho_l);
  s.inv_mass[l] = 1.0 / c.mass_kg;
  s.inv_inertia[l] = 1.0 / c.inertia_kgm2;
  // StringDisturbance::reset: ξ, η from their stationary law.
  for (int k = 0; k < n; ++k) {
    sl.xi[k] = sl.string_rng.normal();
    sl.eta[k] = sl.string_rng.normal();
    s.string_k[k][l] = std::max(0.0, sl.k0 * (1.0 + sl.sig_k * sl.xi[k]));
    s.string_rest[k][l] = sl.l0 + sl.sig_l * sl.eta[k];
  }
}

void Batch::advance_strings(int l) {
  // StringDisturbance::advance.
  BatchState& s = *st_;
  Slot& sl = slots_[l];
  const double gk = sl.gain_k, gl = sl.gain_l;
  for (int k = 0; k < sl.strings; ++k) {
    sl.xi[k] = sl.rho_k * sl.xi[k] + gk * sl.string_rng.normal();
    sl.eta[k] = sl.rho_l * sl.eta[k] + gl * sl.string_rng.normal();
    s.string_k[k][l] = std::max(0.0, sl.k0 * (1.0 + sl.sig_k * sl.xi[k]));
    s.string_rest[k][l] = sl.l0 + sl.sig_l * sl.eta[k];
  }
}

void Batch::load_pid(int l, const rt::SixAxisPidLaw& law) {
  BatchState& s = *st_;
  for (int a = 0; a < rt::kAxes; ++a) {
    const rt::Pid& pid = law.pid[static_cast<std::size_t>(a)];
    const rt::PidConfig& c = pid.config();
    const rt::PidCoefficients k = rt::pid_coefficients(c, pid.sample_time());
    s.kp[a][l] = c.kp;
    s.wp[a][l] = c.setpoint_weight_p;
    s.wd[a][l] = c.setpoint_weight_d;
    s.bi[a][l] = k.bi;
    s.ad[a][l] = k.ad;
    s.bd[a][l] = k.bd;
    s.ao[a][l] = pid.sample_time() / pid.tracking_time_constant();
    s.u_min[a][l] = c.u_min;
    s.u_max[a][l] = c.u_max;
    s.anti_windup[a][l] = c.anti_windup == rt::AntiWindup::kNone              ? 0.0
                          : c.anti_windup == rt::AntiWindup::kBackCalculation ? 1.0
                                                                              : 2.0;
    const auto i = static_cast<std::size_t>(a);
    s.ff_p[a][l] = law.ff_p[i];
    s.ff_v[a][l] = law.ff_v[i];
    s.ff_a[a][l] = law.ff_a[i];
    s.ctrl_ks[a][l] = law.ks[i];
    s.safety_limit[a][l] = law.safety.limit(a);
  }
  s.feedforward[l] = law.feedforward ? 1.0 : 0.0;
  s.hold[l] = law.hold ? 1.0 : 0.0;
  s.preshape[l] = 0.0;
  s.limit[l] = law.limit;
  s.check_reference[l] = law.safety.checks_reference() ? 1.0 : 0.0;
  slots_[l].safety = law.safety;
}

void Batch::load_mrhinf(int l, const rt::SixAxisMrHinfLaw& law) {
  BatchState& s = *st_;
  for (int a = 0; a < rt::kAxes; ++a) {
    const auto i = static_cast<std::size_t>(a);
    // The bank's coefficients (rt::SisoFilterBank::configure): the runner's realisation, zero
    // beyond the filter's own states.
    const lti::StateSpace r = law.hinf[i].realisation();
    const auto n = static_cast<int>(r.nx());
    for (int p = 0; p < detail::kMaxFilterStates; ++p) {
      for (int q = 0; q < detail::kMaxFilterStates; ++q)
        s.fa[p][q][a][l] = (p < n && q < n) ? r.A()(p, q) : 0.0;
      s.fb[p][a][l] = p < n ? r.B()(p, 0) : 0.0;
      s.fc[p][a][l] = p < n ? r.C()(0, p) : 0.0;
    }
    s.fd[a][l] = r.D()(0, 0);
    const rt::VelocityEstimator& e = law.estimator[i];
    for (auto& c : s.est_c) c[a][l] = 0.0;
    switch (e.kind()) {
      case rt::VelocityEstimatorKind::kKalman: {
        const rt::SteadyStateKalman& k = e.kalman();
        s.est_c[0][a][l] = k.transition(0, 0);
        s.est_c[1][a][l] = k.transition(0, 1);
        s.est_c[2][a][l] = k.transition(1, 0);
        s.est_c[3][a][l] = k.transition(1, 1);
        s.est_c[4][a][l] = k.input_gain(0);
        s.est_c[5][a][l] = k.input_gain(1);
        s.est_c[6][a][l] = k.gain_position();
        s.est_c[7][a][l] = k.gain_velocity();
        break;
      }
      case rt::VelocityEstimatorKind::kFilteredDifference:
        s.est_c[0][a][l] = e.filtered_difference().sample_time();
        s.est_c[1][a][l] = e.filtered_difference().pole();
        break;
      case rt::VelocityEstimatorKind::kAlphaBeta:
        s.est_c[0][a][l] = e.alpha_beta().sample_time();
        s.est_c[1][a][l] = e.alpha_beta().gains().alpha;
        s.est_c[2][a][l] = e.alpha_beta().gains().beta;
        break;
    }
    s.k_q[a][l] = law.k_q[i];
    s.k_v[a][l] = law.k_v[i];
    s.k_r[a][l] = law.k_r[i];
    for (int c = 0; c < 6; ++c) s.rm[c][a][l] = law.reference_model[i][static_cast<std::size_t>(c)];
    s.pre_v[a][l] = law.pre_v[i];
    s.pre_a[a][l] = law.pre_a[i];
    s.ctrl_ks[a][l] = law.ks[i];
    s.safety_limit[a][l] = law.safety.limit(a);
  }
  s.feedforward[l] = 0.0;
  s.hold[l] = law.hold ? 1.0 : 0.0;
  s.preshape[l] = law.preshape ? 1.0 : 0.0;
  s.limit[l] = law.limit;
  s.check_reference[l] = law.safety.checks_reference() ? 1.0 : 0.0;
  s.init_pending[l] = 1.0;
  s.est_pending[l] = 1.0;
  slots_[l].safety = law.safety;
}

/// Zeroes every per-lane element of slot l (state, coefficients and inputs), with the divisors
/// at 1 so that an idle lane computes finite numbers.
void zero_lane(BatchState& s, int l) {
  // BatchState is arrays of kMaxLanes doubles after its shape: lane l is every kMaxLanes-th.
  auto* base = reinterpret_cast<unsigned char*>(&s);
  const std::size_t first = offsetof(BatchState, noise);
  static_assert(sizeof(BatchState) % sizeof(double) == 0);
  for (std::size_t off = first + static_cast<std::size_t>(l) * sizeof(double);
       off + sizeof(double) <= sizeof(BatchState); off += kMaxLanes * sizeof(double)) {
    const double zero = 0.0;
    std::memcpy(base + off, &zero, sizeof zero);
  }
  s.lsb[l] = 1.0;
  for (int a = 0; a < rt::kAxes; ++a) {
    s.ctrl_ks[a][l] = 1.0;
    s.est_c[0][a][l] = 1.0;
  }
  for (auto& z : s.anchor_z) z[l] = 1.0;
}

void Batch::start(const BatchedLane& lane, std::size_t index, bool wide) {
  int l = 0;
  while (slots_[l].active) ++l;
  if (active_ == 0) {
    st_->shape = shape_of(lane);
    k_ = wide ? &wide_ : &narrow_;
  }
  ++active_;
  Slot& sl = slots_[l];
  sl = Slot();
  sl.active = true;
  sl.index = index;
  sl.lane = &lane;
  sl.Ts = sample_time(lane);
  sl.steps = run_steps(lane);
  sl.path = lane.spec.path;
  sl.disturbance = lane.spec.disturbance;
  sl.until_record = 1;
  sl.result.trace.reserve(
      static_cast<std::size_t>((sl.steps / lane.spec.record_every + 1) * kTraceColumns));
  // SimulatedManipulator's construction (validation, the plant's discretization) and begin().
  const SimulatedManipulator machine(lane.model, lane.sim, lane.disturbance, sl.Ts);
  zero_lane(*st_, l);
  load_plant(l, lane, machine);
  sl.noise.reseed(derive_seed(lane.spec.seed, 1));
  sl.string_rng.reseed(derive_seed(lane.spec.seed, 2));
  load_strings(l, lane);
  load_path(l);
  if (const auto* p = std::get_if<rt::SixAxisPidLaw>(&lane.law)) load_pid(l, *p);
  if (const auto* m = std::get_if<rt::SixAxisMrHinfLaw>(&lane.law)) load_mrhinf(l, *m);
  st_->has_model[l] = lane.has_model ? 1.0 : 0.0;
}

void Batch::release(const Slot* slot) {
  const auto l = static_cast<int>(slot - slots_);
  slots_[l].active = false;
  slots_[l].result = RunResult{};
  zero_lane(*st_, l);
  --active_;
}

/// SimulatedManipulator's noise stream and reference of slot l, and the statistics window. A
/// circle's reference is computed per sample by the inputs kernel; the others are constant for
/// t ≥ 0 (a step from t = 0, a hold), so they are evaluated once.
void Batch::load_path(int l) {
  BatchState& s = *st_;
  Slot& sl = slots_[l];
  for (int q = 0; q < 4; ++q) s.rng[q][l] = sl.noise.engine().state()[q];
  s.k[l] = 0.0;
  s.ts[l] = sl.Ts;
  s.threshold[l] = sl.lane->spec.transient_s - 0.5 * sl.Ts;
  s.measured_n[l] = 0.0;
  const bool circle = sl.path.kind == PathKind::kCircle;
  s.circle[l] = circle ? 1.0 : 0.0;
  s.radius[l] = sl.path.radius_m;
  s.omega[l] = sl.path.omega_rad_s;
  s.ramp[l] = sl.path.ramp_s;
  s.cos_step[l] = std::cos(sl.path.omega_rad_s * sl.Ts);
  s.sin_step[l] = std::sin(sl.path.omega_rad_s * sl.Ts);
  rt::Reference ref;
  evaluate_path(sl.path, 0.0, ref);
  for (int a = 0; a < rt::kAxes; ++a) {
    const auto i = static_cast<std::size_t>(a);
    s.ref_p[a][l] = circle ? 0.0 : ref.position[i];
    s.ref_v[a][l] = circle ? 0.0 : ref.velocity[i];
    s.ref_a[a][l] = circle ? 0.0 : ref.acceleration[i];
  }
}

int Batch::block_length() const {
  constexpr std::int64_t resync = SimulatedManipulator::kResync;
  constexpr std::int64_t every = SimulatedManipulator::kIrregularityEvery;
  std::int64_t n = detail::kBlock;
  for (int l = 0; l < k_->lanes; ++l) {
    const Slot& sl = slots_[l];
    if (!sl.active) continue;
    n = std::min(
        {n, static_cast<std::int64_t>(sl.until_record), sl.steps - sl.k, resync - sl.k % resync});
    if (sl.disturbance) n = std::min(n, every - sl.k % every);
  }
  return static_cast<int>(n);
}

/// SimulatedManipulator::read's exact cos ωt, sin ωt at k = 0, kResync, 2·kResync, … (rotated
/// by ω·Ts in between).
void Batch::start_block() {
  BatchState& s = *st_;
  for (int l = 0; l < k_->lanes; ++l) {
    const Slot& sl = slots_[l];
    if (!sl.active || sl.path.kind != PathKind::kCircle ||
        sl.k % SimulatedManipulator::kResync != 0)
      continue;
    const double t = static_cast<double>(sl.k) * sl.Ts;
    s.cos_wt[l] = std::cos(sl.path.omega_rad_s * t);
    s.sin_wt[l] = std::sin(sl.path.omega_rad_s * t);
    s.resync[l] = 1.0;
  }
}

/// The trip of slot l at sample k: its reason (SafetyMonitor::check) and time.
void Batch::trip(int l, std::int64_t k) {
  BatchState& s = *st_;
  Slot& sl = slots_[l];
  rt::AxisVector y;
  rt::Reference ref;
  for (int a = 0; a < rt::kAxes; ++a) {
    const auto i = static_cast<std::size_t>(a);
    y[i] = s.y[a][l];
    ref.position[i] = s.ref_p[a][l];
    ref.velocity[i] = s.ref_v[a][l];
    ref.acceleration[i] = s.ref_a[a][l];
  }
  sl.result.tripped = true;
  sl.result.trip_reason = sl.safety.check(y, ref);
  sl.result.trip_time_s = static_cast<double>(k) * sl.Ts;
}

/// run_closed_loop's trace row; the string force columns come after the plant's sub-step 0.
void Batch::record(int l, std::int64_t k, bool force_columns) {
  BatchState& s = *st_;
  Slot& sl = slots_[l];
  std::vector<double>& tr = sl.result.trace;
  if (force_columns) {
    const std::size_t row = tr.size() - kTraceColumns;
    for (int c = 0; c < 3; ++c)
      tr[row + static_cast<std::size_t>(kForceX + c)] = sl.disturbance ? s.string_force[c][l] : 0.0;
    return;
  }
  const double t = static_cast<double>(k) * sl.Ts;
  const double row[kTraceColumns] = {t,
                                     s.ref_p[0][l],
                                     s.ref_p[1][l],
                                     s.x[0][0][l],
                                     s.x[0][1][l],
                                     s.ex[l],
                                     s.ey[l],
                                     s.emx[l],
                                     s.emy[l],
                                     s.u[0][l],
                                     s.u[1][l],
                                     s.x[0][2][l],
                                     s.x[0][3][l],
                                     s.x[0][4][l],
                                     s.x[0][5][l],
                                     0.0,
                                     0.0,
                                     0.0};
  tr.insert(tr.end(), row, row + kTraceColumns);
}

void Batch::finish(int l, bool stopped) {
  BatchState& s = *st_;
  Slot& sl = slots_[l];
  RunResult& r = sl.result;
  r.stopped = stopped;
  r.steps = sl.k;
  const auto measured = static_cast<std::int64_t>(s.measured_n[l]);
  r.vs_path = error_stats(s.sx[l], s.sy[l], s.mx[l], s.my[l], measured);
  r.vs_model = sl.lane->has_model ? error_stats(s.msx[l], s.msy[l], s.mmx[l], s.mmy[l], measured)
                                  : ErrorStats{};
}

void Batch::run(const BatchedOptions& options, std::vector<Slot*>& finished) {
  BatchState& s = *st_;
  const int W = k_->lanes;
  std::int64_t unreported = 0;
  for (;;) {
    if (options.stop != nullptr && options.stop->load(std::memory_order_relaxed)) {
      for (int l = 0; l < W; ++l)
        if (slots_[l].active) {
          finish(l, true);
          finished.push_back(&slots_[l]);
        }
      break;
    }
    // A block of n samples: the deviates drawn ahead, the driver's per-lane work at its end.
    const int n = block_length();
    start_block();
    k_->normals(s, n);
    for (int j = 0; j < n; ++j) {
      const bool last = j == n - 1;
      k_->inputs(s, j);
      if (k_->sense_and_control(s))
        for (int l = 0; l < W; ++l)
          if (s.new_trip[l] != 0.0 && slots_[l].active) trip(l, slots_[l].k + j);
      if (last)
        for (int l = 0; l < W; ++l) {
          Slot& sl = slots_[l];
          sl.record_pending = sl.active && sl.until_record == n;
          if (sl.record_pending) record(l, sl.k + j, false);
        }
      k_->actuate_and_advance(s);
    }
    bool any_done = false;
    for (int l = 0; l < W; ++l) {
      Slot& sl = slots_[l];
      if (!sl.active) continue;
      if (sl.record_pending) record(l, sl.k + n - 1, true);
      sl.k += n;
      sl.until_record -= n;
      if (sl.until_record == 0) sl.until_record = sl.lane->spec.record_every;
      unreported += n;
      if (sl.disturbance && sl.k % SimulatedManipulator::kIrregularityEvery == 0)
        advance_strings(l);
      if (sl.k == sl.steps) {
        finish(l, false);
        finished.push_back(&sl);
        any_done = true;
      }
    }
    if (options.progress != nullptr && unreported >= 4096) {
      options.progress->fetch_add(unreported, std::memory_order_relaxed);
      unreported = 0;
    }
    if (any_done) break;
  }
  if (options.progress != nullptr)
    options.progress->fetch_add(unreported, std::memory_order_relaxed);
}

}  // namespace

std::vector<RunResult> run_batched(const std::vector<BatchedLane>& lanes,
                                   const BatchedOptions& options) {
  for (const BatchedLane& lane : lanes) validate(lane);
  const SimdPath path = options.path ? *options.path : simd_path_from_environment();
  demand(simd_path_supported(path), "run_batched",
         std::string("this CPU lacks the instruction set of the path ") + to_string(path));
  const detail::BatchKernels& narrow = kernels(path, 1);
  const detail::BatchKernels& wide = kernels(path, 2);

  // Lanes of one shape next to each other, the longest runs of a shape first (so that a long
  // run does not start last and keep one worker busy alone; a lane's numbers do not depend on
  // its batch), in their order otherwise.
  std::vector<std::size_t> order(lanes.size());
  std::vector<BatchShape> shapes(lanes.size());
  std::vector<std::int64_t> length(lanes.size());
  for (std::size_t i = 0; i < lanes.size(); ++i)
    order[i] = i, shapes[i] = shape_of(lanes[i]), length[i] = run_steps(lanes[i]);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const auto ka = shape_key(shapes[a]), kb = shape_key(shapes[b]);
    return ka < kb || (!(kb < ka) && length[a] > length[b]);
  });
  // group_end[pos]: the end of the run of positions with the shape of order[pos].
  std::vector<std::size_t> group_end(lanes.size());
  for (std::size_t pos = lanes.size(); pos-- > 0;)
    group_end[pos] = pos + 1 < lanes.size() && shapes[order[pos]] == shapes[order[pos + 1]]
                         ? group_end[pos + 1]
                         : pos + 1;

  std::vector<RunResult> results(lanes.size());
  std::vector<double> lane_samples(lanes.size(), 0.0);
  std::vector<int> lane_worker(lanes.size(), 0);
  std::atomic<std::size_t> cursor{0};
  std::mutex mu;
  std::exception_ptr error;
  const int workers = std::max(1, std::min<int>(options.workers, static_cast<int>(lanes.size())));
  std::vector<double> worker_cpu(static_cast<std::size_t>(workers), 0.0);
  std::vector<double> worker_wall(static_cast<std::size_t>(workers), 0.0);
  std::vector<double> worker_samples(static_cast<std::size_t>(workers), 0.0);

  auto worker = [&](int w) {
    try {
      const auto t0 = std::chrono::steady_clock::now();
      const double cpu0 = thread_cpu_seconds();
      Batch batch(narrow, wide);
      std::vector<Slot*> finished;
      std::size_t held = lanes.size();  // fetched, waiting for a batch of its shape
      bool exhausted = false;
      for (;;) {
        while (batch.has_free_slot()) {
          std::size_t pos = held;
          if (pos == lanes.size()) {
            if (exhausted) break;
            pos = cursor.fetch_add(1);
            if (pos >= lanes.size()) {
              exhausted = true;
              break;
            }
          }
          held = lanes.size();
          const std::size_t i = order[pos];
          if (!batch.compatible(shapes[i])) {
            held = pos;
            break;
          }
          // Wide only when every worker can fill a wide batch with the shape's remaining runs.
          batch.start(lanes[i], i,
                      group_end[pos] - pos >= static_cast<std::size_t>(workers * wide.lanes));
        }
        if (batch.active() == 0) {
          if (held == lanes.size() && exhausted) break;
          continue;
        }
        finished.clear();
        batch.run(options, finished);
        for (Slot* sl : finished) {
          const std::size_t i = sl->index;
          results[i] = std::move(sl->result);
          lane_samples[i] = static_cast<double>(results[i].steps);
          lane_worker[i] = w;
          if (options.on_done) {
            std::lock_guard<std::mutex> lock(mu);
            options.on_done(i, results[i]);
          }
        }
        for (const Slot* sl : finished) batch.release(sl);
        if (options.stop != nullptr && options.stop->load()) break;
      }
      worker_cpu[static_cast<std::size_t>(w)] = thread_cpu_seconds() - cpu0;
      worker_wall[static_cast<std::size_t>(w)] =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    } catch (...) {
      std::lock_guard<std::mutex> lock(mu);
      if (!error) error = std::current_exception();
      cursor = lanes.size();
    }
  };
  std::vector<std::thread> pool;
  for (int w = 1; w < workers; ++w) pool.emplace_back(worker, w);
  worker(0);
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  for (std::size_t i = 0; i < lanes.size(); ++i)
    worker_samples[static_cast<std::size_t>(lane_worker[i])] += lane_samples[i];
  for (std::size_t i = 0; i < lanes.size(); ++i) {
    const auto w = static_cast<std::size_t>(lane_worker[i]);
    const double share = worker_samples[w] > 0 ? lane_samples[i] / worker_samples[w] : 0.0;
    results[i].cpu_s = worker_cpu[w] * share;
    results[i].wall_s = worker_wall[w] * share;
  }
  return results;
}

}  // namespace maglev::sim
