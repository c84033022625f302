#pragma once
/// @file Time response of a linear system to a sampled input (MATLAB/Octave `lsim`).
#include <string_view>

#include "core/types.h"
#include "lti/state_space.h"

namespace maglev::lti {

/// How a continuous system sees the input between samples.
enum class InputHold {
  kZoh,  ///< held constant over each interval [t_k, t_{k+1})
  kFoh,  ///< interpolated linearly between u_k and u_{k+1}
};

/// "zoh" / "foh" ↔ the enum; InvalidInput on any other name.
InputHold input_hold_from_string(std::string_view name);

struct SimulationResult {
  Vector t;  ///< the sample times (as given)
  Matrix y;  ///< N×p: row k is y(t_k) = C x(t_k) + D u_k
  Matrix x;  ///< N×n: row k is x(t_k)
};

/// Simulates from x(t_0) = x0 (empty: zero) with input samples U (N×m, row k at t_k).
/// - t must be strictly increasing and uniform: |t_{k+1} − t_k − (t_1 − t_0)| ≤
///   kUniformTolerance·(t_1 − t_0); the step used is Δ = (t_{N−1} − t_0)/(N − 1).
/// - continuous: exact discretization over one step Δ (the hold matrices of discretize.h), then
///     zoh: x_{k+1} = Φ x_k + Γ1 u_k;
///     foh: x_{k+1} = Φ x_k + (Γ1 − Γ2) u_k + Γ2 u_{k+1}
///   (Franklin, Powell & Workman 1998, §6.3; Octave's `lsim` uses foh).
/// - discrete: Δ must equal Ts (same relative tolerance); x_{k+1} = A x_k + B u_k; only zoh
///   (InvalidInput for foh: a discrete system has no inter-sample input).
/// InvalidInput on shape mismatches, non-finite values, or non-uniform t.
SimulationResult lsim(const StateSpace& sys, const Vector& t, const Matrix& U,
                      const Vector& x0 = Vector(), InputHold hold = InputHold::kZoh);

/// −1 when t is strictly increasing and uniform (see lsim); otherwise the first index k ≥ 1 at
/// which t(k) − t(k−1) differs from t(1) − t(0) (or is not positive).
Eigen::Index first_nonuniform_sample(const Vector& t);

/// Relative tolerance on the uniformity of t (and on Δ = Ts for discrete systems): times written
/// in decimal to ~10 significant digits still count as uniform.
inline constexpr double kUniformTolerance = 1e-6;

}  // namespace maglev::lti
