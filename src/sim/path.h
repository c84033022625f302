#pragma once
/// @file Reference paths p(t) with their first two derivatives (rt::Reference): the circle of the
/// paper's experiments (PAPER section 4), a step and a hold. The levitation axes z, ψ, φ are
/// always regulated at 0.
#include <string>

#include "realtime/controller.h"

namespace maglev::sim {

enum class PathKind { kCircle, kStep, kHold };
PathKind path_kind_from_string(const std::string& s);  ///< "circle" | "step" | "hold"
std::string to_string(PathKind k);

/// circle: p = ρ(t)·R [cos ωt, sin ωt] in x–y, centred on the rest position, with the radius
///   blended in by ρ(t) = 10τ³ − 15τ⁴ + 6τ⁵, τ = t/ramp (C², so that ṗ and p̈ exist and the
///   pre-shaped reference of SYSTEM.md stays bounded); ramp = 0 starts on the circle at (R, 0).
/// step: p_axis = step for t ≥ 0 (derivatives 0), every other axis 0.
/// hold: p ≡ 0.
struct PathSpec {
  PathKind kind = PathKind::kCircle;
  double radius_m = 0.3e-3;
  double omega_rad_s = 3.141592653589793;
  double ramp_s = 0.25;
  int step_axis = rt::kX;
  double step_m = 0.1e-3;
};

/// p(t), ṗ(t), p̈(t). No allocation.
void evaluate_path(const PathSpec& path, double t, rt::Reference& ref) noexcept;
/// The same with cos ωt, sin ωt supplied by the caller (a circle evaluated on a fixed grid can
/// rotate them by a recurrence instead of calling the trigonometric functions every sample).
void evaluate_path(const PathSpec& path, double t, double cos_wt, double sin_wt,
                   rt::Reference& ref) noexcept;

}  // namespace maglev::sim
