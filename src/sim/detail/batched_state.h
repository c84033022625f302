#pragma once
/// @file The batched loop's lanes in structure-of-arrays form (sim/batched_closed_loop.h): every
/// quantity of a lane is element [l] of an array of kMaxLanes doubles, so that one operation of
/// the single-run code becomes one loop over the lanes (SIMD). The kernels (batched_kernels.h)
/// run the arithmetic on this state; the driver (batched_closed_loop.cpp) fills the inputs (sensor
/// noise, reference), handles trips, traces, the string irregularity and the lanes' starts and
/// ends.
#include <cstddef>
#include <cstdint>

namespace maglev::sim::detail {

inline constexpr int kMaxLanes = 8;         ///< the widest batch (AVX2 two registers, AVX-512F one)
inline constexpr int kAxes6 = 6;            ///< q = [x y z ψ φ θ]
inline constexpr int kMaxFilterStates = 8;  ///< rt::SisoFilterBank's kMaxStates
inline constexpr int kMaxStringLanes = 16;  ///< StringDisturbance::kMaxStrings
inline constexpr int kGapTerms = 6;         ///< TruePlant::kGapTerms

inline constexpr int kBlock = 16;  ///< the most samples of one block (noise drawn ahead)

using Lanes = double[kMaxLanes];
using AxisLanes = Lanes[kAxes6];
using WordLanes = std::uint64_t[kMaxLanes];

/// Which controller law the batch runs (every lane of a batch the same).
enum class BatchLaw : std::uint8_t { kPid, kMrHinf };
/// rt::VelocityEstimatorKind, per batch.
enum class BatchEstimator : std::uint8_t { kFilteredDifference, kKalman, kAlphaBeta };

/// What every lane of a batch shares: the shape of the arithmetic.
struct BatchShape {
  BatchLaw law = BatchLaw::kPid;
  BatchEstimator estimator = BatchEstimator::kKalman;
  int filter_states = 0;  ///< MR-H∞: the H∞ filters' bank width (1..8)
  int substeps = 1;
  int strings = 0;    ///< 0: the disturbance is off in every lane
  bool delay = true;  ///< computation_delay_samples == 1
  bool gap = true;    ///< gap_force_exponent ≠ 0
  bool adc = true;    ///< adc_bits > 0
  bool operator==(const BatchShape&) const = default;
};

struct alignas(64) BatchState {
  BatchShape shape;
  /// The ziggurat's layer edges x[0..128] and f(x[i]) (sim/random.h; the driver sets them).
  const double* zig_x = nullptr;
  const double* zig_f = nullptr;

  // --- inputs of a sample ---
  /// Every array from here on is a multiple of 64 bytes, so that this alignment puts each lane
  /// array on a cache line of its own: no register's load or store splits across two lines.
  alignas(64) AxisLanes noise;    ///< standard normal deviates of the sensor
  AxisLanes ref_p, ref_v, ref_a;  ///< p, ṗ, p̈
  Lanes measured;                 ///< 1: the sample is in the statistics window
  Lanes has_model;                ///< 1: the errors against q_m are accumulated

  // --- the sensor noise's stream (xoshiro256** words) and the deviates of a block ---
  WordLanes rng[4];
  AxisLanes noise_block[kBlock];  ///< [j][a]: sample j of the block, axis a

  // --- the sample clock and the circle (SimulatedManipulator::read, evaluate_path) ---
  Lanes k;                          ///< the sample index as a double (exact below 2^53)
  Lanes ts, threshold, measured_n;  ///< Ts, transient − Ts/2, the samples measured so far
  Lanes circle;  ///< 1: the path is a circle (else the reference is constant, set once)
  Lanes resync;  ///< 1: cos_wt, sin_wt hold cos ωt, sin ωt of this sample (no rotation)
  Lanes cos_wt, sin_wt, cos_step, sin_step;
  Lanes radius, omega, ramp;

  // --- sensor ---
  AxisLanes sensor_gain, sensor_sigma;
  Lanes full_scale, lsb;
  AxisLanes y;  ///< the sensor's reading (output of the sample)

  // --- controller, common ---
  AxisLanes ctrl_ks;
  AxisLanes safety_limit;
  Lanes check_reference;
  Lanes tripped;   ///< latched (1) after the safety check failed
  Lanes new_trip;  ///< 1: tripped in this sample (the driver finds the reason)
  Lanes hold, preshape, feedforward;
  Lanes limit;
  AxisLanes u;        ///< the command of the sample
  AxisLanes q_model;  ///< q_m (SI) after the step
  AxisLanes u_held, u_prev, u_prev2;

  // --- PID ---
  AxisLanes kp, wp, wd, bi, ad, bd, ao, u_min, u_max, anti_windup;  ///< anti_windup: 0, 1, 2
  AxisLanes ff_p, ff_v, ff_a;
  AxisLanes pid_i, pid_d, pid_ed_prev;
  Lanes pid_have_prev;

  // --- MR-H∞ ---
  AxisLanes fa[kMaxFilterStates][kMaxFilterStates];
  AxisLanes fb[kMaxFilterStates], fc[kMaxFilterStates];
  AxisLanes fd;
  AxisLanes fx[kMaxFilterStates];
  /// Estimator coefficients: Kalman Φ00 Φ01 Φ10 Φ11 Γ0 Γ1 L_q L_v; filtered difference h, a;
  /// α-β h, α, β.
  AxisLanes est_c[8];
  AxisLanes est_q, est_v;
  Lanes est_pending;
  AxisLanes k_q, k_v, k_r;
  AxisLanes rm[6];  ///< p11 p12 p21 p22 g1 g2
  AxisLanes qm1, qm2;
  AxisLanes pre_v, pre_a;
  Lanes init_pending;

  // --- errors ---
  Lanes ex, ey, emx, emy;
  Lanes sx, sy, mx, my, msx, msy, mmx, mmy;

  // --- actuator and true plant ---
  AxisLanes pending;  ///< the command written last sample (one sample of delay)
  AxisLanes p00, p01, p10, p11, psi0, psi1, th0, th1, ga0, ga1;
  AxisLanes force_map[kAxes6];  ///< G[row][col]
  AxisLanes ka, force_gain, gap_scale;
  Lanes gap_series[kGapTerms];
  Lanes alpha, command_limit;
  AxisLanes x[3];  ///< q, q̇, i
  AxisLanes held_current, held_force;

  // --- strings ---
  Lanes ring_x[kMaxStringLanes], ring_y[kMaxStringLanes], ring_z[kMaxStringLanes];
  Lanes anchor_x[kMaxStringLanes], anchor_y[kMaxStringLanes], anchor_z[kMaxStringLanes];
  Lanes string_k[kMaxStringLanes], string_rest[kMaxStringLanes];
  Lanes string_c, inv_mass, inv_inertia;
  AxisLanes string_force;  ///< the generalised force at the sample's start (sub-step 0)
};
static_assert(offsetof(BatchState, noise) % 64 == 0 && sizeof(BatchState) % 64 == 0);

/// RandomStream::normal_from(bits) on lane l's stream in s.rng (words read and written back):
/// the deviates the ziggurat's fast path rejects. Compiled for the x86-64 baseline
/// (batched_closed_loop.cpp), so that the kernels share no inline code of sim/random.h.
double ziggurat_rest(BatchState& s, int l, std::uint64_t bits) noexcept;

/// One instruction set's kernels, each over the first `lanes` lanes of the state.
struct BatchKernels {
  const char* name;
  int lanes;
  /// The sensor's six deviates of each of the next n ≤ kBlock samples, lane by lane in
  /// RandomStream::normal's order, into noise_block.
  void (*normals)(BatchState& s, int n);
  /// Sample j of the block: its deviates into noise, the circle's reference, the statistics
  /// window; then k advances.
  void (*inputs)(BatchState& s, int j);
  /// Sensor and ADC, the safety check, the controller's step, the errors of the sample; true if
  /// a lane tripped in this sample (its new_trip is 1).
  bool (*sense_and_control)(BatchState& s);
  /// Command (finite, saturated, delayed), then the true plant's sub-steps with the gap force
  /// and the strings.
  void (*actuate_and_advance)(BatchState& s);
};

/// The kernels over one or two registers of lanes (two: two chains overlap; one: a batch half as
/// wide, for shapes with few lanes).
const BatchKernels& baseline_kernels(int registers);
const BatchKernels& avx2_kernels(int registers);
const BatchKernels& avx512_kernels(int registers);

}  // namespace maglev::sim::detail
