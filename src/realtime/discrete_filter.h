#pragma once
/// @file Allocation-free runner of a discrete LTI system (a discretized controller or filter):
///
///     x[k+1] = A x[k] + B u[k],    y[k] = C x[k] + D u[k]          (lti/state_space.h, Ts > 0)
///
/// configure() validates, optionally changes the state coordinates to a better-conditioned
/// realisation (the transfer function is unchanged), and copies the matrices into storage owned
/// by the object; step() then runs the recurrence with plain loops over that storage: no
/// allocation, no exception, bounded work O(n² + n·m + p·n + p·m).
///
/// Why a change of coordinates: a controller such as PAPER eq. 16 written in companion form has
/// coefficients from 1e2 to 5e10; its discretized state matrix is badly scaled and rounding in the
/// recurrence then costs digits. Diagonal scaling (Parlett–Reinsch, as LAPACK dgebal/MATLAB ssbal,
/// by powers of 2 so that the scaling itself is exact) equalises the row and column norms of
/// [A B; C 0]; Gramian balancing (Moore 1981, IEEE TAC 26(1); Laub et al. 1987, IEEE TAC 32(2))
/// makes the controllability and observability Gramians equal and diagonal, the realisation
/// least sensitive to coefficient rounding among the classic ones (Mullis & Roberts 1976).
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "lti/state_space.h"

namespace maglev::rt {

/// The state coordinates the runner uses (all realise the same transfer function).
enum class Realisation : std::uint8_t {
  kAsGiven,   ///< the matrices exactly as given
  kScaled,    ///< diagonal similarity T = diag(2^k_i) balancing [A B; C 0] (exact in binary)
  kBalanced,  ///< Gramian-balanced; demands a stable (|λ(A)| < 1), minimal system
};

struct DiscreteFilterOptions {
  Realisation realisation = Realisation::kScaled;
  /// Output the previous step's result: y_out[k] = y[k − 1] (see delay_line.h for which
  /// component models the computation delay in the loop; analysis only, not in the simulator).
  bool one_sample_delay = false;
};

class DiscreteFilter {
 public:
  /// Validates `sys` (discrete: Ts > 0; finite; at least one input and one output) and allocates.
  /// Throws InvalidInput ("DiscreteFilter::configure: ...") on a continuous system, or when
  /// kBalanced is asked of an unstable or non-minimal system (the message says which).
  void configure(const lti::StateSpace& sys, const DiscreteFilterOptions& options = {});

  /// SISO fast path: one sample. Precondition: nu() == ny() == 1 (checked in configure-time
  /// `is_siso()`; calling it on a MIMO filter uses only u[0] and returns y[0]). For n ≤
  /// kUnrolledStates the loops run with the state dimension known at compile time (fully
  /// unrolled); the summation order is the same for every n, so the result is bitwise the one of
  /// the generic loop (and of the MIMO path).
  double step(double u) noexcept {
    switch (n_) {
      case 0:
        return step_fixed<0>(u);
      case 1:
        return step_fixed<1>(u);
      case 2:
        return step_fixed<2>(u);
      case 3:
        return step_fixed<3>(u);
      case 4:
        return step_fixed<4>(u);
      case 5:
        return step_fixed<5>(u);
      case 6:
        return step_fixed<6>(u);
      case 7:
        return step_fixed<7>(u);
      case 8:
        return step_fixed<8>(u);
      default:
        return step_sized(u, n_);
    }
  }
  /// State dimensions with a compile-time-unrolled SISO step.
  static constexpr std::size_t kUnrolledStates = 8;

  /// MIMO: one sample, u of size nu(), y of size ny() (preconditions, not checked in release).
  void step(std::span<const double> u, std::span<double> y) noexcept;

  /// x = 0 (and the delayed output = 0).
  void reset() noexcept;

  /// Bumpless start at the steady state for a constant input u: x = (I − A)⁻¹ B u, so the
  /// output stays at the DC value y = (C (I − A)⁻¹ B + D) u from the first step on. Returns false
  /// (and leaves the state unchanged) when A has an eigenvalue at z = 1 (no steady state).
  bool initialise_steady_state(std::span<const double> u) noexcept;
  /// SISO form of initialise_steady_state().
  bool initialise_steady_state(double u) noexcept;

  /// The steady-state output for a constant input (the DC gain times u); NaN without a steady
  /// state. SISO.
  double steady_state_output(double u) const noexcept;

  std::size_t nx() const noexcept { return n_; }
  std::size_t nu() const noexcept { return m_; }
  std::size_t ny() const noexcept { return p_; }
  bool is_siso() const noexcept { return m_ == 1 && p_ == 1; }
  bool has_output_delay() const noexcept { return delay_; }
  double sample_time() const noexcept { return ts_; }
  /// The realisation actually run (after the change of coordinates), for inspection and tests.
  lti::StateSpace realisation() const;
  /// The state in the runner's coordinates.
  std::span<const double> state() const noexcept { return {x_cur(), n_}; }

 private:
  std::size_t n_ = 0, m_ = 0, p_ = 0;
  double ts_ = 0.0;
  bool delay_ = false;
  bool has_steady_state_ = false;
  // row-major copies
  std::vector<double> a_, b_, c_, d_;
  std::vector<double> ss_;  ///< (I − A)⁻¹ B, n×m row-major, when has_steady_state_
  /// x[k] and x[k+1] side by side (2n); `cur_` (0 or n) says which half holds x[k]. An offset,
  /// not a pointer, so that copies of the filter stay independent.
  std::vector<double> xs_;
  std::size_t cur_ = 0;
  std::vector<double> y_delayed_, y_scratch_;
  double* x_cur() noexcept { return xs_.data() + cur_; }
  const double* x_cur() const noexcept { return xs_.data() + cur_; }
  double* x_next() noexcept { return xs_.data() + (n_ - cur_); }

  /// The one-sample delay of the output (SISO), when configured.
  double finish(double y) noexcept {
    if (delay_) std::swap(y, y_delayed_[0]);
    return y;
  }
  /// y = c·x + d·u, x ← A x + b·u with n states, the summation in the order of the MIMO path (so
  /// that both give bitwise the same result). Inlined: with n a constant (step_fixed) the
  /// compiler unrolls it.
  [[gnu::always_inline]] inline double step_sized(double u, std::size_t n) noexcept {
    const double* a = a_.data();
    const double* b = b_.data();
    const double* c = c_.data();
    const double* x = x_cur();
    double* xn = x_next();
    double y = 0.0;
    for (std::size_t j = 0; j < n; ++j) y += c[j] * x[j];
    y += d_[0] * u;
    const std::size_t m = m_;
    for (std::size_t i = 0; i < n; ++i) {
      double s = 0.0;
      for (std::size_t j = 0; j < n; ++j) s += a[i * n + j] * x[j];
      xn[i] = s + b[i * m] * u;
    }
    cur_ = n - cur_;
    return finish(y);
  }
  template <std::size_t N>
  double step_fixed(double u) noexcept {
    return step_sized(u, N);
  }
};

}  // namespace maglev::rt

namespace maglev::rt {

/// L SISO DiscreteFilters of at most kMaxStates states stepped together, lane by lane: the
/// coefficients are stored by (row, column, lane), so that each multiply-add of the recurrence
/// runs over the L lanes at once (SIMD) instead of one filter after the other. A six-axis
/// controller steps its six axis filters this way.
///
/// Each lane computes exactly the operations of its filter's DiscreteFilter::step(double), in
/// the same order; a lane with fewer states than the widest is padded with zero coefficients
/// after its own, which add +0 terms (the value is unchanged; at most the sign of an exact zero
/// differs). So the outputs equal the individual filters' (tested). No allocation after
/// configure(); step() is noexcept.
template <std::size_t L>
class SisoFilterBank {
 public:
  static constexpr std::size_t kMaxStates = 8;

  /// Copies the realisations of `filters` (each SISO with nx() ≤ kMaxStates, no output delay).
  /// Returns false (and leaves the bank unconfigured) otherwise.
  bool configure(const std::array<DiscreteFilter, L>& filters) {
    n_ = 0;
    configured_ = false;
    for (const DiscreteFilter& f : filters) {
      if (!f.is_siso() || f.nx() > kMaxStates || f.has_output_delay()) return false;
      n_ = std::max(n_, f.nx());
    }
    a_.fill(0.0);
    b_.fill(0.0);
    c_.fill(0.0);
    d_.fill(0.0);
    for (std::size_t l = 0; l < L; ++l) {
      const lti::StateSpace r = filters[l].realisation();
      const auto nl = static_cast<std::size_t>(r.nx());
      for (std::size_t i = 0; i < nl; ++i) {
        const auto ii = static_cast<Eigen::Index>(i);
        for (std::size_t j = 0; j < nl; ++j)
          a_[(i * kMaxStates + j) * L + l] = r.A()(ii, static_cast<Eigen::Index>(j));
        b_[i * L + l] = r.B()(ii, 0);
        c_[i * L + l] = r.C()(0, ii);
      }
      d_[l] = r.D()(0, 0);
    }
    configured_ = true;
    reset();
    return true;
  }
  bool configured() const noexcept { return configured_; }
  std::size_t nx() const noexcept { return n_; }

  void reset() noexcept { x_.fill(0.0); }

  /// y_l = c_l·x_l + d_l·u_l, x_l ← A_l x_l + b_l·u_l for every lane l.
  void step(const std::array<double, L>& u, std::array<double, L>& y) noexcept {
    switch (n_) {
      case 1:
        return step_fixed<1>(u, y);
      case 2:
        return step_fixed<2>(u, y);
      case 3:
        return step_fixed<3>(u, y);
      case 4:
        return step_fixed<4>(u, y);
      case 5:
        return step_fixed<5>(u, y);
      case 6:
        return step_fixed<6>(u, y);
      case 7:
        return step_fixed<7>(u, y);
      case 8:
        return step_fixed<8>(u, y);
      default:
        return step_fixed<0>(u, y);
    }
  }

 private:
  template <std::size_t N>
  void step_fixed(const std::array<double, L>& u, std::array<double, L>& y) noexcept {
    for (std::size_t l = 0; l < L; ++l) y[l] = 0.0;
    for (std::size_t j = 0; j < N; ++j)
      for (std::size_t l = 0; l < L; ++l) y[l] += c_[j * L + l] * x_[j * L + l];
    for (std::size_t l = 0; l < L; ++l) y[l] += d_[l] * u[l];
    alignas(16) double xn[(N > 0 ? N : 1) * L];
    for (std::size_t i = 0; i < N; ++i) {
      double s[L];
      for (std::size_t l = 0; l < L; ++l) s[l] = 0.0;
      for (std::size_t j = 0; j < N; ++j)
        for (std::size_t l = 0; l < L; ++l)
          s[l] += a_[(i * kMaxStates + j) * L + l] * x_[j * L + l];
      for (std::size_t l = 0; l < L; ++l) xn[i * L + l] = s[l] + b_[i * L + l] * u[l];
    }
    for (std::size_t k = 0; k < N * L; ++k) x_[k] = xn[k];
  }

  alignas(16) std::array<double, kMaxStates * kMaxStates * L> a_{};
  alignas(16) std::array<double, kMaxStates * L> b_{}, c_{}, x_{};
  alignas(16) std::array<double, L> d_{};
  std::size_t n_ = 0;
  bool configured_ = false;
};

}  // namespace maglev::rt
