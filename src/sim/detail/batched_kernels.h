#pragma once
/// @file The batched loop's arithmetic (sim/batched_closed_loop.h), written once with GCC's
/// vector extensions and compiled once per instruction set: batched_kernels_{baseline,avx2,
/// avx512}.cpp include this header with their own -m flags. A V is two registers of doubles
/// (Pack<Native, R>, R = 1 or 2: W = 2/4 baseline, 4/8 AVX2, 8 AVX-512F), each operation applied to
/// each register, so that with R = 2 every kernel runs two independent dependency chains side by
/// side (one V of a double width would do the same, but GCC lowers comparisons on vectors wider
/// than the hardware's element by element). Everything here has internal linkage and uses compiler
/// builtins only, so that no function compiled for a wider instruction set can be shared with (and
/// run by) the code of another (the one-definition rule would let the linker pick any copy of an
/// inline function); the ziggurat's rare slow path is therefore a call into the baseline code
/// (ziggurat_rest).
///
/// Every lane performs exactly the IEEE operations of the single-run code, in its order: the
/// kernels are compiled with -ffp-contract=off and without -ffast-math (-fno-math-errno and
/// -fno-trapping-math only drop errno and the assumption that a floating-point exception may
/// trap; no result changes), a select replaces each branch (both sides are computed, one kept;
/// the selects on the trip and first-sample flags are left out of a sample in which no lane has
/// either), and the sums run in the single-run code's order. The comments name the single-run
/// function each block repeats.
#include <immintrin.h>

#include <utility>

#include "sim/detail/batched_state.h"

namespace maglev::sim::detail {
namespace {

/// One register of doubles of the translation unit's instruction set.
#if defined(__AVX512F__)
typedef double Native __attribute__((vector_size(64)));
#elif defined(__AVX__)
typedef double Native __attribute__((vector_size(32)));
#else
typedef double Native __attribute__((vector_size(16)));
#endif
using NativeMask = decltype(Native{} < Native{});
typedef unsigned long long NativeWord __attribute__((vector_size(sizeof(Native))));

/// Xoshiro256::operator() on the streams of one register's lanes (x·5 and x·9 as shifts and
/// adds: the same words modulo 2^64).
struct XoshiroWords {
  NativeWord s0, s1, s2, s3;
  [[gnu::always_inline]] static NativeWord rotl(NativeWord x, int k) {
    return (x << k) | (x >> (64 - k));
  }
  [[gnu::always_inline]] NativeWord next() {
    const NativeWord m5 = (s1 << 2) + s1;
    const NativeWord r = rotl(m5, 7);
    const NativeWord result = (r << 3) + r;
    const NativeWord t = s1 << 17;
    s2 ^= s0;
    s3 ^= s1;
    s1 ^= s2;
    s0 ^= s3;
    s2 ^= t;
    s3 = rotl(s3, 45);
    return result;
  }
};

/// X[i] and X[i + 1] of every lane's layer index i (the hardware's gather where it has one).
[[gnu::always_inline]] inline void gather_layer(const double* X, NativeWord i, Native& xi,
                                                Native& xn) {
#if defined(__AVX512F__)
  const __m512i idx = (__m512i)i;
  // The masked form: GCC 12 warns of the unmasked one's uninitialised source.
  xi = (Native)_mm512_mask_i64gather_pd(_mm512_setzero_pd(), 0xFF, idx, X, 8);
  xn = (Native)_mm512_mask_i64gather_pd(_mm512_setzero_pd(), 0xFF, idx, X + 1, 8);
#elif defined(__AVX2__)
  const __m256i idx = (__m256i)i;
  xi = (Native)_mm256_i64gather_pd(X, idx, 8);
  xn = (Native)_mm256_i64gather_pd(X + 1, idx, 8);
#else
  for (std::size_t l = 0; l < sizeof(Native) / sizeof(double); ++l) {
    xi[l] = X[i[l]];
    xn[l] = X[i[l] + 1];
  }
#endif
}

/// (bits >> 11) · 2^−53 exactly, as RandomStream: the 53-bit integer as two exact halves.
[[gnu::always_inline]] inline Native unit_interval(NativeWord bits) {
  const NativeWord n = bits >> 11;
  const NativeWord exponent = NativeWord{} + 0x4330000000000000ULL;  // 2^52
  const Native hi = (Native)((n >> 32) | exponent) - 4503599627370496.0;
  const Native lo = (Native)((n & 0xffffffffULL) | exponent) - 4503599627370496.0;
  return (hi * 4294967296.0 + lo) * (1.0 / 9007199254740992.0);
}

/// R registers side by side (R = 1 or 2): every operation is applied to each, so that with
/// R = 2 each kernel runs two independent dependency chains (a sample's plant and string
/// arithmetic is one long chain per lane) and the second's operations fill the first's latency.
template <class T, int R>
struct Pack {
  T r[R];
};
template <class T, int R, class F>
[[gnu::always_inline]] inline auto each(F f) {
  Pack<decltype(f(0)), R> out;
  for (int i = 0; i < R; ++i) out.r[i] = f(i);
  return out;
}
template <class T, int R>
[[gnu::always_inline]] inline Pack<T, R> operator-(Pack<T, R> x) {
  return each<T, R>([&](int i) { return -x.r[i]; });
}
template <class T, int R>
[[gnu::always_inline]] inline Pack<T, R> operator~(Pack<T, R> x) {
  return each<T, R>([&](int i) { return ~x.r[i]; });
}
#define MAGLEV_PACK_OP(op)                                                     \
  template <class T, int R>                                                    \
  [[gnu::always_inline]] inline auto operator op(Pack<T, R> x, Pack<T, R> y) { \
    return each<T, R>([&](int i) { return x.r[i] op y.r[i]; });                \
  }                                                                            \
  template <class T, int R>                                                    \
  [[gnu::always_inline]] inline auto operator op(Pack<T, R> x, double y) {     \
    return each<T, R>([&](int i) { return x.r[i] op y; });                     \
  }                                                                            \
  template <class T, int R>                                                    \
  [[gnu::always_inline]] inline auto operator op(double x, Pack<T, R> y) {     \
    return each<T, R>([&](int i) { return x op y.r[i]; });                     \
  }
MAGLEV_PACK_OP(+)
MAGLEV_PACK_OP(-)
MAGLEV_PACK_OP(*)
MAGLEV_PACK_OP(/)
MAGLEV_PACK_OP(<)
MAGLEV_PACK_OP(>)
MAGLEV_PACK_OP(<=)
MAGLEV_PACK_OP(>=)
MAGLEV_PACK_OP(==)
MAGLEV_PACK_OP(!=)
#undef MAGLEV_PACK_OP
template <class T, int R>
[[gnu::always_inline]] inline Pack<T, R> operator&(Pack<T, R> x, Pack<T, R> y) {
  return each<T, R>([&](int i) { return x.r[i] & y.r[i]; });
}
template <class T, int R>
[[gnu::always_inline]] inline Pack<T, R> operator|(Pack<T, R> x, Pack<T, R> y) {
  return each<T, R>([&](int i) { return x.r[i] | y.r[i]; });
}
template <class T, int R>
[[gnu::always_inline]] inline Pack<T, R>& operator+=(Pack<T, R>& x, Pack<T, R> y) {
  return x = x + y;
}
template <class T, int R>
[[gnu::always_inline]] inline Pack<T, R>& operator&=(Pack<T, R>& x, Pack<T, R> y) {
  return x = x & y;
}

[[gnu::always_inline]] inline Native sel1(NativeMask m, Native a, Native b) {
  return (Native)(((NativeMask)a & m) | ((NativeMask)b & ~m));
}
[[gnu::always_inline]] inline Native abs1(Native x) {
  return (Native)((NativeMask)x & 0x7fffffffffffffffLL);
}
[[gnu::always_inline]] inline Native copysign1(Native mag, Native sign) {
  return (Native)(((NativeMask)mag & 0x7fffffffffffffffLL) |
                  ((NativeMask)sign & (-0x7fffffffffffffffLL - 1)));
}

/// The kernels over R registers of lanes.
template <int R>
struct Kernels {
  static constexpr int kHalf =
      static_cast<int>(sizeof(Native) / sizeof(double));  ///< lanes of one register
  static constexpr int W = R * kHalf;
  static_assert(W <= kMaxLanes);
  using V = Pack<Native, R>;
  using M = Pack<NativeMask, R>;  ///< comparison results: all bits set or clear

  // The register of the instruction set the translation unit is compiled for.
#if defined(__AVX512F__)
  using H = __m512d;
  [[gnu::always_inline]] static H hsqrt(H x) { return _mm512_mask_sqrt_pd(x, 0xFF, x); }
#elif defined(__AVX__)
  using H = __m256d;
  [[gnu::always_inline]] static H hsqrt(H x) { return _mm256_sqrt_pd(x); }
#else
  using H = __m128d;
  [[gnu::always_inline]] static H hsqrt(H x) { return _mm_sqrt_pd(x); }
#endif

  /// Each register on its own (one copy of a whole pack goes through 16-byte pieces).
  [[gnu::always_inline]] static V ld(const double* p) {
    V v;
    for (int i = 0; i < R; ++i) __builtin_memcpy(&v.r[i], p + i * kHalf, sizeof(Native));
    return v;
  }
  [[gnu::always_inline]] static void st(double* p, V v) {
    for (int i = 0; i < R; ++i) __builtin_memcpy(p + i * kHalf, &v.r[i], sizeof(Native));
  }
  /// x in every lane (x − 0 is x, −0 included).
  [[gnu::always_inline]] static V splat(double x) { return x - V{}; }
  /// A 0/1 flag array as a mask.
  [[gnu::always_inline]] static M is(V flag) { return flag != 0.0; }
  /// m ? a : b lane by lane, as bit operations.
  [[gnu::always_inline]] static V sel(M m, V a, V b) {
    return each<Native, R>([&](int i) { return sel1(m.r[i], a.r[i], b.r[i]); });
  }
  [[gnu::always_inline]] static V vabs(V x) {
    return each<Native, R>([&](int i) { return abs1(x.r[i]); });
  }
  [[gnu::always_inline]] static V vcopysign(V mag, V sign) {
    return each<Native, R>([&](int i) { return copysign1(mag.r[i], sign.r[i]); });
  }
  /// IEEE square root of every lane (the hardware's correctly rounded sqrt).
  [[gnu::always_inline]] static V vsqrt(V x) {
    static_assert(sizeof(Native) == sizeof(H));
    for (int i = 0; i < R; ++i) {
      H h;
      __builtin_memcpy(&h, &x.r[i], sizeof h);
      h = hsqrt(h);
      __builtin_memcpy(&x.r[i], &h, sizeof h);
    }
    return x;
  }
  [[gnu::always_inline]] static V clamp_std(V v, V lo, V hi) {
    return sel(v < lo, lo, sel(hi < v, hi, v));
  }  // std::clamp
  [[gnu::always_inline]] static V clamp_sym(V x, V lim) {
    return sel(x > lim, lim, sel(x < -lim, -lim, x));
  }
  [[gnu::always_inline]] static V zero() { return splat(0.0); }
  /// Whether no lane of m is set.
  [[gnu::always_inline]] static bool none(M m) {
    bool any = false;
    for (int i = 0; i < R; ++i)
      for (int l = 0; l < kHalf; ++l) any |= m.r[i][l] != 0;
    return !any;
  }

  // A steady sample (kSteady): every lane of the batch runs (none tripped) and is past its first
  // sample, so that the selects on those flags keep the same side in every lane and are left out.
  /// run ? a : b (a steady sample: a).
  template <bool kSteady>
  [[gnu::always_inline]] static V if_run(M run, V a, V b) {
    if constexpr (kSteady)
      return a;
    else
      return sel(run, a, b);
  }
  /// first ? a : b (a steady sample: b).
  template <bool kSteady>
  [[gnu::always_inline]] static V if_first(M first, V a, V b) {
    if constexpr (kSteady)
      return b;
    else
      return sel(first, a, b);
  }

  static constexpr double kTwo52 = 4503599627370496.0;
  static constexpr double kDoubleMax = 1.7976931348623157e308;

  // --- RandomStream::normal for every lane: the first draw through the layer's core at once;
  // the rare rest (the wedge, the tail) by ziggurat_rest on the lane's own stream.
  static void normals(BatchState& s, int n) {
    XoshiroWords g[R];
    auto load = [&] {
      for (int h = 0; h < R; ++h) {
        NativeWord* w[4] = {&g[h].s0, &g[h].s1, &g[h].s2, &g[h].s3};
        for (int q = 0; q < 4; ++q)
          __builtin_memcpy(w[q], s.rng[q] + h * kHalf, sizeof(NativeWord));
      }
    };
    auto store = [&] {
      for (int h = 0; h < R; ++h) {
        const NativeWord* w[4] = {&g[h].s0, &g[h].s1, &g[h].s2, &g[h].s3};
        for (int q = 0; q < 4; ++q)
          __builtin_memcpy(s.rng[q] + h * kHalf, w[q], sizeof(NativeWord));
      }
    };
    const double* X = s.zig_x;
    load();
    for (int j = 0; j < n; ++j) {
      for (int a = 0; a < kAxes6; ++a) {
        NativeWord bits[R];
        NativeMask ok[R];
        double* out = s.noise_block[j][a];
        for (int h = 0; h < R; ++h) {
          bits[h] = g[h].next();
          const Native u = unit_interval(bits[h]);
          Native xi, xn;
          gather_layer(X, bits[h] & 127u, xi, xn);
          const Native z = u * xi;
          ok[h] = z < xn;
          const NativeMask negative = (bits[h] & 128u) != 0;
          const Native r = sel1(negative, -z, z);
          __builtin_memcpy(out + h * kHalf, &r, sizeof r);
        }
        NativeMask all = ok[0];
        for (int h = 1; h < R; ++h) all &= ok[h];
        bool rejected = false;
        for (int l = 0; l < kHalf; ++l) rejected |= all[l] == 0;
        if (!rejected) continue;
        store();
        for (int h = 0; h < R; ++h)
          for (int l = 0; l < kHalf; ++l)
            if (ok[h][l] == 0) out[h * kHalf + l] = ziggurat_rest(s, h * kHalf + l, bits[h][l]);
        load();
      }
    }
    store();
  }

  // --- SimulatedManipulator::read's reference (the circle's rotation by ω·Ts, re-synchronised
  // by the driver) and evaluate_path's circle; run_closed_loop's statistics window.
  static void inputs(BatchState& s, int j) {
    for (int a = 0; a < kAxes6; ++a) st(s.noise[a], ld(s.noise_block[j][a]));
    const V t = ld(s.k) * ld(s.ts);
    const M circle = is(ld(s.circle)), resync = is(ld(s.resync));
    const V c0 = ld(s.cos_wt), s0 = ld(s.sin_wt), cs = ld(s.cos_step), ss = ld(s.sin_step);
    const V c = sel(resync, c0, c0 * cs - s0 * ss);
    const V sn = sel(resync, s0, s0 * cs + c0 * ss);
    st(s.cos_wt, c);
    st(s.sin_wt, sn);
    st(s.resync, zero());
    // Radius blend ρ(τ) and its time derivatives.
    const V T = ld(s.ramp);
    const M on = (T > 0.0) & (t < T);
    const V tau = sel(t < 0.0, zero(), t) / T;  // std::max(t, 0.0) / T
    const V t2 = tau * tau, t3 = t2 * tau;
    const V rho = sel(on, t3 * (10.0 - 15.0 * tau + 6.0 * t2), splat(1.0));
    const V drho = sel(on, 30.0 * t2 * (1.0 - 2.0 * tau + t2) / T, zero());
    const V ddrho = sel(on, 60.0 * tau * (1.0 - 3.0 * tau + 2.0 * t2) / (T * T), zero());
    const V w = ld(s.omega), radius = ld(s.radius);
    auto put = [&](double* dst, V v) { st(dst, sel(circle, v, ld(dst))); };
    put(s.ref_p[0], radius * rho * c);
    put(s.ref_p[1], radius * rho * sn);
    put(s.ref_v[0], radius * (drho * c - rho * w * sn));
    put(s.ref_v[1], radius * (drho * sn + rho * w * c));
    put(s.ref_a[0], radius * (ddrho * c - 2.0 * drho * w * sn - rho * w * w * c));
    put(s.ref_a[1], radius * (ddrho * sn + 2.0 * drho * w * c - rho * w * w * sn));
    const V measured = sel(t >= ld(s.threshold), splat(1.0), zero());
    st(s.measured, measured);
    st(s.measured_n, ld(s.measured_n) + measured);
    st(s.k, ld(s.k) + 1.0);
  }

  // --- SimulatedManipulator::read: y = clamp(ks (q + σ w), ±fs), the mid-tread ADC.
  static void sense(BatchState& s) {
    const V fs = ld(s.full_scale), lsb = ld(s.lsb);
    for (int a = 0; a < kAxes6; ++a) {
      V v = ld(s.sensor_gain[a]) * (ld(s.x[0][a]) + ld(s.sensor_sigma[a]) * ld(s.noise[a]));
      v = clamp_std(v, -fs, fs);
      if (s.shape.adc) {
        const V q = v / lsb;
        v = lsb * vcopysign((vabs(q) + kTwo52) - kTwo52, q);
      }
      st(s.y[a], v);
    }
  }

  // --- SafetyMonitor::check's fast path: |y_i| ≤ limit_i and a finite reference; true if a lane
  // trips in this sample.
  static bool safety(BatchState& s) {
    M healthy = zero() == 0.0;
    const M check_ref = is(ld(s.check_reference));
    const V big = splat(kDoubleMax);
    for (int a = 0; a < kAxes6; ++a) {
      healthy &= vabs(ld(s.y[a])) <= ld(s.safety_limit[a]);
      const M finite = (vabs(ld(s.ref_p[a])) <= big) & (vabs(ld(s.ref_v[a])) <= big) &
                       (vabs(ld(s.ref_a[a])) <= big);
      healthy &= finite | ~check_ref;
    }
    const V tripped = ld(s.tripped);
    const M trip = (tripped == 0.0) & ~healthy;
    st(s.new_trip, sel(trip, splat(1.0), zero()));
    st(s.tripped, sel(trip, splat(1.0), tripped));
    return !none(trip);
  }

  // --- SixAxisPid::step with rt::Pid::step inline.
  template <bool kSteady>
  static void control_pid(BatchState& s) {
    const M run = ld(s.tripped) == 0.0;
    const M ffon = is(ld(s.feedforward)), hold = is(ld(s.hold)), have = is(ld(s.pid_have_prev));
    const V lim = ld(s.limit);
    for (int a = 0; a < kAxes6; ++a) {
      const V p = ld(s.ref_p[a]);
      const V ffv =
          (ld(s.ff_p[a]) * p + ld(s.ff_v[a]) * ld(s.ref_v[a])) + ld(s.ff_a[a]) * ld(s.ref_a[a]);
      const V ff = sel(ffon, ffv, zero());
      const V r = ld(s.ctrl_ks[a]) * p, y = ld(s.y[a]);
      const V e = r - y;
      const V ep = ld(s.wp[a]) * r - y;
      const V ed = ld(s.wd[a]) * r - y;
      const V ed_prev = if_first<kSteady>(~have, ed, ld(s.pid_ed_prev[a]));
      const V pterm = ld(s.kp[a]) * ep;
      const V d = ld(s.ad[a]) * ld(s.pid_d[a]) + ld(s.bd[a]) * (ed - ed_prev);
      const V i0 = ld(s.pid_i[a]);
      const V v = ((pterm + i0) + d) + ff;
      const V umin = ld(s.u_min[a]), umax = ld(s.u_max[a]);
      const V u = clamp_std(v, umin, umax);
      const V bi = ld(s.bi[a]);
      const V i_plain = i0 + bi * e;
      const V i_back = i0 + (bi * e + ld(s.ao[a]) * (u - v));
      const M winding = ((v > umax) & (e > 0.0)) | ((v < umin) & (e < 0.0));
      const V mode = ld(s.anti_windup[a]);
      const V i1 = sel(mode == 0.0, i_plain, sel(mode == 1.0, i_back, sel(winding, i0, i_plain)));
      const V law = clamp_sym(u, lim);
      const V held = ld(s.u_held[a]);
      st(s.u[a], if_run<kSteady>(run, sel(hold, held, law), zero()));
      st(s.u_held[a], if_run<kSteady>(run, sel(hold, law, held), zero()));
      st(s.q_model[a], if_run<kSteady>(run, p, ld(s.q_model[a])));
      st(s.pid_d[a], if_run<kSteady>(run, d, ld(s.pid_d[a])));
      st(s.pid_ed_prev[a], if_run<kSteady>(run, ed, ld(s.pid_ed_prev[a])));
      st(s.pid_i[a], if_run<kSteady>(run, i1, i0));
    }
    if (!kSteady) st(s.pid_have_prev, sel(run, splat(1.0), ld(s.pid_have_prev)));
  }

  // --- SisoFilterBank<6>::step_fixed<N> over the axes of every lane: u_h = K(err).
  template <int N, bool kSteady>
  [[gnu::always_inline]] static V hinf_bank(BatchState& s, int a, V err, M run) {
    V x[N > 0 ? N : 1];
    for (int j = 0; j < N; ++j) x[j] = ld(s.fx[j][a]);
    V uh = zero();
    for (int j = 0; j < N; ++j) uh += ld(s.fc[j][a]) * x[j];
    uh += ld(s.fd[a]) * err;
    for (int i = 0; i < N; ++i) {
      V acc = zero();
      for (int j = 0; j < N; ++j) acc += ld(s.fa[i][j][a]) * x[j];
      st(s.fx[i][a], if_run<kSteady>(run, acc + ld(s.fb[i][a]) * err, x[i]));
    }
    return uh;
  }

  // --- The three estimators' step(y, u_prev) (realtime/velocity_estimator.h): the velocity.
  template <bool kSteady>
  [[gnu::always_inline]] static V estimate(BatchState& s, int a, V y, V uact, M run) {
    const M pending = is(ld(s.est_pending));
    const V q = ld(s.est_q[a]), v = ld(s.est_v[a]);
    V q1, v1;
    switch (s.shape.estimator) {
      case BatchEstimator::kKalman: {
        const V qp = ld(s.est_c[0][a]) * q + ld(s.est_c[1][a]) * v + ld(s.est_c[4][a]) * uact;
        const V vp = ld(s.est_c[2][a]) * q + ld(s.est_c[3][a]) * v + ld(s.est_c[5][a]) * uact;
        const V innovation = y - qp;
        q1 = if_first<kSteady>(pending, y, qp + ld(s.est_c[6][a]) * innovation);
        v1 = if_first<kSteady>(pending, v, vp + ld(s.est_c[7][a]) * innovation);
        break;
      }
      case BatchEstimator::kFilteredDifference: {
        // est_q holds y[k−1]; pending: no previous sample yet.
        const V h = ld(s.est_c[0][a]), pole = ld(s.est_c[1][a]);
        const V prev = if_first<kSteady>(pending, y - h * v, q);
        const V raw = (y - prev) / h;
        q1 = y;
        v1 = pole * v + (1.0 - pole) * raw;
        break;
      }
      default: {
        const V h = ld(s.est_c[0][a]);
        const V qp = q + h * v;
        const V residual = y - qp;
        q1 = if_first<kSteady>(pending, y, qp + ld(s.est_c[1][a]) * residual);
        v1 = if_first<kSteady>(pending, v, v + ld(s.est_c[2][a]) / h * residual);
        break;
      }
    }
    st(s.est_q[a], if_run<kSteady>(run, q1, q));
    st(s.est_v[a], if_run<kSteady>(run, v1, v));
    return v1;
  }

  // --- SixAxisMrHinf::step.
  template <int N, bool kSteady>
  static void control_mrhinf(BatchState& s) {
    const M run = ld(s.tripped) == 0.0;
    const M init = is(ld(s.init_pending)) & run;
    const M hold = is(ld(s.hold)), preshape = is(ld(s.preshape));
    const V lim = ld(s.limit);
    for (int a = 0; a < kAxes6; ++a) {
      const V y = ld(s.y[a]);
      const V qm1 = if_first<kSteady>(init, y, ld(s.qm1[a]));
      const V qm2 = if_first<kSteady>(init, zero(), ld(s.qm2[a]));
      const V up = ld(s.u_prev[a]);
      const V uact = sel(hold, up, ld(s.u_prev2[a]));
      const V ks = ld(s.ctrl_ks[a]);
      const V qmeas = y / ks;
      const V uh = hinf_bank<N, kSteady>(s, a, y - qm1, run);
      const V vel = estimate<kSteady>(s, a, qmeas, uact, run);
      const V p0 = ld(s.ref_p[a]);
      const V pp = p0 + (ld(s.pre_v[a]) * ld(s.ref_v[a]) + ld(s.pre_a[a]) * ld(s.ref_a[a]));
      const V p = sel(preshape, pp, p0);
      const V r = ks * p;
      const V ur = ld(s.k_q[a]) * y + ld(s.k_v[a]) * ks * vel + ld(s.k_r[a]) * r;
      const V law = clamp_sym(ur - uh, lim);
      const V n1 = ld(s.rm[0][a]) * qm1 + ld(s.rm[1][a]) * qm2 + ld(s.rm[4][a]) * r;
      const V n2 = ld(s.rm[2][a]) * qm1 + ld(s.rm[3][a]) * qm2 + ld(s.rm[5][a]) * r;
      st(s.q_model[a], if_run<kSteady>(run, qm1 / ks, ld(s.q_model[a])));
      st(s.qm1[a], if_run<kSteady>(run, n1, qm1));
      st(s.qm2[a], if_run<kSteady>(run, n2, qm2));
      const V held = ld(s.u_held[a]);
      st(s.u[a], if_run<kSteady>(run, sel(hold, held, law), zero()));
      st(s.u_held[a], if_run<kSteady>(run, sel(hold, law, held), zero()));
      st(s.u_prev2[a], if_run<kSteady>(run, up, zero()));
      st(s.u_prev[a], if_run<kSteady>(run, law, zero()));
    }
    if (!kSteady) {
      st(s.init_pending, sel(run, zero(), ld(s.init_pending)));
      st(s.est_pending, sel(run, zero(), ld(s.est_pending)));
    }
  }

  /// One error's sum of squares and maximum of |e| over the lanes of m.
  [[gnu::always_inline]] static void add(M m, double* sum, double* max, V e) {
    const V sm = ld(sum), mx = ld(max), ae = vabs(e);
    st(sum, sel(m, sm + e * e, sm));
    st(max, sel(m, sel(mx < ae, ae, mx), mx));  // std::max(mx, |e|)
  }

  // --- run_closed_loop's errors on the true position and their accumulation.
  static void errors(BatchState& s) {
    const V ex = ld(s.ref_p[0]) - ld(s.x[0][0]);
    const V ey = ld(s.ref_p[1]) - ld(s.x[0][1]);
    const M model = is(ld(s.has_model));
    const V emx = sel(model, ld(s.q_model[0]) - ld(s.x[0][0]), zero());
    const V emy = sel(model, ld(s.q_model[1]) - ld(s.x[0][1]), zero());
    st(s.ex, ex);
    st(s.ey, ey);
    st(s.emx, emx);
    st(s.emy, emy);
    const M in = is(ld(s.measured));
    const M in_model = in & model;
    add(in, s.sx, s.mx, ex);
    add(in, s.sy, s.my, ey);
    add(in_model, s.msx, s.mmx, emx);
    add(in_model, s.msy, s.mmy, emy);
  }

  /// The MR-H∞ step with the bank width of the batch's shape, each width 0 … kMaxFilterStates
  /// its own instantiation (BatchShape::filter_states).
  template <bool kSteady>
  static void control_mrhinf_of_shape(BatchState& s) {
    control_mrhinf_of_width<kSteady>(s, std::make_integer_sequence<int, kMaxFilterStates + 1>{});
  }
  template <bool kSteady, int... W>
  static void control_mrhinf_of_width(BatchState& s, std::integer_sequence<int, W...>) {
    const int width = s.shape.filter_states < kMaxFilterStates ? s.shape.filter_states
                                                               : kMaxFilterStates;
    ((width == W ? control_mrhinf<W, kSteady>(s) : void()), ...);
  }

  static bool sense_and_control(BatchState& s) {
    sense(s);
    const bool new_trip = safety(s);
    const M tripped = is(ld(s.tripped));
    if (s.shape.law == BatchLaw::kPid) {
      if (none(tripped | (ld(s.pid_have_prev) == 0.0)))
        control_pid<true>(s);
      else
        control_pid<false>(s);
    } else {
      if (none(tripped | is(ld(s.init_pending)) | is(ld(s.est_pending))))
        control_mrhinf_of_shape<true>(s);
      else
        control_mrhinf_of_shape<false>(s);
    }
    errors(s);
    return new_trip;
  }

  // --- StringDisturbance::generalised_force and add_acceleration.
  /// The strings' acceleration f·(1/m or 1/J) per axis into sa; `save`: f into string_force.
  static void strings(BatchState& s, V (&sa)[kAxes6], const V (&q)[kAxes6], const V (&qd)[kAxes6],
                      bool save) {
    V f[kAxes6];
    for (auto& x : f) x = zero();
    const V ax = q[3], ay = q[4], az = q[5];
    const V wx = qd[3], wy = qd[4], wz = qd[5];
    const V c = ld(s.string_c);
    for (int k = 0; k < s.shape.strings; ++k) {
      const V rx = ld(s.ring_x[k]), ry = ld(s.ring_y[k]), rz = ld(s.ring_z[k]);
      const V a0 = rx + ay * rz - az * ry;
      const V a1 = ry + az * rx - ax * rz;
      const V a2 = rz + ax * ry - ay * rx;
      const V v0 = qd[0] + wy * a2 - wz * a1;
      const V v1 = qd[1] + wz * a0 - wx * a2;
      const V v2 = qd[2] + wx * a1 - wy * a0;
      const V d0 = ld(s.anchor_x[k]) - (q[0] + a0);
      const V d1 = ld(s.anchor_y[k]) - (q[1] + a1);
      const V d2 = ld(s.anchor_z[k]) - (q[2] + a2);
      const V len = vsqrt(d0 * d0 + d1 * d1 + d2 * d2);
      const V e0 = d0 / len, e1 = d1 / len, e2 = d2 / len;
      const V stretch = len - ld(s.string_rest[k]);
      const V ldot = -(e0 * v0 + e1 * v1 + e2 * v2);
      const V pull = ld(s.string_k[k]) * stretch + c * ldot;
      const V t = sel(stretch > 0.0, sel(pull > 0.0, pull, zero()), zero());
      const M take = t != 0.0;  // a slack string adds nothing (not even 0·NaN)
      const V F0 = t * e0, F1 = t * e1, F2 = t * e2;
      f[0] = sel(take, f[0] + F0, f[0]);
      f[1] = sel(take, f[1] + F1, f[1]);
      f[2] = sel(take, f[2] + F2, f[2]);
      f[3] = sel(take, f[3] + (a1 * F2 - a2 * F1), f[3]);
      f[4] = sel(take, f[4] + (a2 * F0 - a0 * F2), f[4]);
      f[5] = sel(take, f[5] + (a0 * F1 - a1 * F0), f[5]);
    }
    const V im = ld(s.inv_mass), ii = ld(s.inv_inertia);
    for (int a = 0; a < kAxes6; ++a) sa[a] = f[a] * (a < 3 ? im : ii);
    if (save)
      for (int a = 0; a < kAxes6; ++a) st(s.string_force[a], f[a]);
  }

  /// G·v, each row summed from its first term (Eigen's order for the fixed 6×6 product).
  static void force_product(const BatchState& s, const V (&v)[kAxes6], V (&out)[kAxes6]) {
    for (int r = 0; r < kAxes6; ++r) {
      V h = ld(s.force_map[r][0]) * v[0];
      for (int c = 1; c < kAxes6; ++c) h += ld(s.force_map[r][c]) * v[c];
      out[r] = h;
    }
  }

  // --- SimulatedManipulator::write and advance_one_sample, TruePlant::hold_command, advance,
  // add_gap_acceleration.
  static void actuate_and_advance(BatchState& s) {
    const V lim = ld(s.command_limit), big = splat(kDoubleMax);
    V hc[kAxes6], hf[kAxes6];
    for (int a = 0; a < kAxes6; ++a) {
      V v = ld(s.u[a]);
      v = sel(vabs(v) <= big, v, zero());  // a DAC cannot output NaN
      v = clamp_std(v, -lim, lim);
      const V cmd = s.shape.delay ? ld(s.pending[a]) : v;
      st(s.pending[a], v);
      hc[a] = ld(s.ka[a]) * cmd;
    }
    force_product(s, hc, hf);
    V q[kAxes6], qd[kAxes6], cur[kAxes6];
    for (int a = 0; a < kAxes6; ++a) {
      q[a] = ld(s.x[0][a]);
      qd[a] = ld(s.x[1][a]);
      cur[a] = ld(s.x[2][a]);
    }
    const V alpha = ld(s.alpha);
    for (int sub = 0; sub < s.shape.substeps; ++sub) {
      // The strings first: the gap force and G·i (independent of them) fill the time their square
      // roots and divisions take.
      V sa[kAxes6];
      if (s.shape.strings > 0) strings(s, sa, q, qd, sub == 0);
      V f0[kAxes6];
      force_product(s, cur, f0);
      V acc[kAxes6];
      for (auto& x : acc) x = zero();
      if (s.shape.gap) {
        for (int a = 0; a < kAxes6; ++a) {
          const V d = q[a] * ld(s.gap_scale[a]);
          const V d2 = d * d;
          V g = ld(s.gap_series[kGapTerms - 1]);
          for (int t = kGapTerms - 2; t >= 0; --t) g = g * d2 + ld(s.gap_series[t]);
          acc[a] += ld(s.force_gain[a]) * (g * d2) * cur[a];
        }
      }
      if (s.shape.strings > 0)
        for (int a = 0; a < kAxes6; ++a) acc[a] = acc[a] + sa[a];
      for (int a = 0; a < kAxes6; ++a) {
        const V qa = q[a], va = qd[a];
        q[a] = ld(s.p00[a]) * qa + ld(s.p01[a]) * va + ld(s.psi0[a]) * f0[a] +
               ld(s.th0[a]) * hf[a] + ld(s.ga0[a]) * acc[a];
        qd[a] = ld(s.p10[a]) * qa + ld(s.p11[a]) * va + ld(s.psi1[a]) * f0[a] +
                ld(s.th1[a]) * hf[a] + ld(s.ga1[a]) * acc[a];
        cur[a] = alpha * cur[a] + (1.0 - alpha) * hc[a];
      }
    }
    for (int a = 0; a < kAxes6; ++a) {
      st(s.x[0][a], q[a]);
      st(s.x[1][a], qd[a]);
      st(s.x[2][a], cur[a]);
      st(s.held_current[a], hc[a]);
      st(s.held_force[a], hf[a]);
    }
  }

  static constexpr BatchKernels table(const char* name) {
    return BatchKernels{name, W, &normals, &inputs, &sense_and_control, &actuate_and_advance};
  }
};

}  // namespace
}  // namespace maglev::sim::detail
