#include "sim/path.h"

#include <cmath>

#include "core/errors.h"

namespace maglev::sim {

PathKind path_kind_from_string(const std::string& s) {
  if (s == "circle") return PathKind::kCircle;
  if (s == "step") return PathKind::kStep;
  if (s == "hold") return PathKind::kHold;
  throw InvalidInput("unknown path \"" + s + "\" (circle|step|hold), path");
}

std::string to_string(PathKind k) {
  switch (k) {
    case PathKind::kCircle:
      return "circle";
    case PathKind::kStep:
      return "step";
    case PathKind::kHold:
      return "hold";
  }
  return "?";
}

void evaluate_path(const PathSpec& path, double t, rt::Reference& ref) noexcept {
  const double wt = path.omega_rad_s * t;
  evaluate_path(path, t, std::cos(wt), std::sin(wt), ref);
}

void evaluate_path(const PathSpec& path, double t, double c, double s,
                   rt::Reference& ref) noexcept {
  ref = rt::Reference{};
  switch (path.kind) {
    case PathKind::kHold:
      return;
    case PathKind::kStep:
      if (t >= 0.0) ref.position[static_cast<std::size_t>(path.step_axis)] = path.step_m;
      return;
    case PathKind::kCircle:
      break;
  }
  // Radius blend ρ(τ) and its time derivatives.
  double rho = 1.0, drho = 0.0, ddrho = 0.0;
  if (path.ramp_s > 0.0 && t < path.ramp_s) {
    const double T = path.ramp_s, tau = std::max(t, 0.0) / T;
    const double t2 = tau * tau, t3 = t2 * tau;
    rho = t3 * (10.0 - 15.0 * tau + 6.0 * t2);
    drho = 30.0 * t2 * (1.0 - 2.0 * tau + t2) / T;
    ddrho = 60.0 * tau * (1.0 - 3.0 * tau + 2.0 * t2) / (T * T);
  }
  const double w = path.omega_rad_s, R = path.radius_m;
  ref.position[rt::kX] = R * rho * c;
  ref.position[rt::kY] = R * rho * s;
  ref.velocity[rt::kX] = R * (drho * c - rho * w * s);
  ref.velocity[rt::kY] = R * (drho * s + rho * w * c);
  ref.acceleration[rt::kX] = R * (ddrho * c - 2.0 * drho * w * s - rho * w * w * c);
  ref.acceleration[rt::kY] = R * (ddrho * s + 2.0 * drho * w * c - rho * w * w * s);
}

}  // namespace maglev::sim
