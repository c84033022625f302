#include "manipulator/admissible_range.h"

#include <cmath>
#include <limits>

#include "core/checks.h"

namespace maglev::manipulator {

namespace {

bool stable_at(const lti::Polynomial& D, const lti::Polynomial& N, double g) {
  return lti::is_hurwitz(lti::add_polynomials(D, N * g));
}

/// Bisects on log g between a (outcome sa) and b (the other outcome) to a few ulp.
double boundary(const lti::Polynomial& D, const lti::Polynomial& N, double a, double b, bool sa) {
  for (int it = 0; it < 200; ++it) {
    const double m = std::sqrt(a * b);
    if (!(m > std::min(a, b) && m < std::max(a, b))) break;
    if (std::abs(b - a) <= 4.0 * std::numeric_limits<double>::epsilon() * std::max(a, b)) break;
    if (stable_at(D, N, m) == sa)
      a = m;
    else
      b = m;
  }
  return std::sqrt(a * b);
}

}  // namespace

std::vector<GainInterval> stable_gain_set(const lti::Polynomial& D, const lti::Polynomial& N,
                                          double g_min, double g_max, int grid_points) {
  demand(g_min > 0.0 && g_max > g_min && std::isfinite(g_max), "stable_gain_set",
         "need 0 < g_min < g_max < inf");
  demand(grid_points >= 2, "stable_gain_set", "need at least 2 grid points");
  std::vector<GainInterval> out;
  const double ratio = std::pow(g_max / g_min, 1.0 / (grid_points - 1));
  double g_prev = g_min;
  bool s_prev = stable_at(D, N, g_prev);
  double start = g_min;
  for (int i = 1; i < grid_points; ++i) {
    const double g = (i == grid_points - 1) ? g_max : g_min * std::pow(ratio, i);
    const bool s = stable_at(D, N, g);
    if (s != s_prev) {
      const double b = boundary(D, N, g_prev, g, s_prev);
      if (s)
        start = b;
      else
        out.push_back({start, b});
    }
    g_prev = g;
    s_prev = s;
  }
  if (s_prev) out.push_back({start, std::numeric_limits<double>::infinity()});
  return out;
}

std::vector<GainInterval> intersect(const std::vector<GainInterval>& a,
                                    const std::vector<GainInterval>& b) {
  std::vector<GainInterval> out;
  for (const auto& x : a)
    for (const auto& y : b) {
      const double lo = std::max(x.lo, y.lo), hi = std::min(x.hi, y.hi);
      if (lo < hi) out.push_back({lo, hi});
    }
  return out;
}

std::vector<GainInterval> scaled(const std::vector<GainInterval>& a, double k) {
  std::vector<GainInterval> out;
  for (const auto& x : a) out.push_back({x.lo / k, x.hi / k});
  return out;
}

double geometric_middle(const GainInterval& i) { return std::sqrt(i.lo * i.hi); }

AdmissibleRanges admissible_ranges(const ManipulatorModel& model, const ControllerConfig& config) {
  AdmissibleRanges r;
  for (int i = 0; i < kAxes; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const AxisModel& ax = model.axes[ui];
    AxisAdmissibleRange& a = r.axes[ui];
    a.axis = i;
    a.k_f = ax.k_f;
    // PID: (s² + a1 s + a0)·den_C + g·num_C.
    const lti::TransferFunction pid = pid_transfer_function(config.pid.axes[ui]);
    a.pid_g = stable_gain_set(lti::multiply_polynomials(axis_denominator(ax), pid.den(0, 0)),
                              pid.num(0, 0));
    a.has_published_hinf = has_published_hinf(i);
    if (a.has_published_hinf) {
      const lti::TransferFunction k = published_hinf(i);
      const double wn = config.reference_model.omega_n[ui];
      const double z = config.reference_model.zeta[ui];
      // eq. 9 closed with u_h = ∓K q_e: (s² + 2ζωn s + ωn²)·den ± g·num.
      const lti::Polynomial d =
          lti::multiply_polynomials(lti::Polynomial{{1.0, 2.0 * z * wn, wn * wn}}, k.den(0, 0));
      a.hinf_g = stable_gain_set(d, k.num(0, 0));
      a.hinf_g_amplifying = stable_gain_set(d, k.num(0, 0) * -1.0);
      a.g = intersect(a.pid_g, a.hinf_g);
    } else {
      a.g = a.pid_g;
    }
    a.ka_ks = scaled(a.g, ax.k_f);
  }
  r.ka_ks_xy = intersect(r.axes[rt::kX].ka_ks, r.axes[rt::kY].ka_ks);
  r.ka_ks_theta = r.axes[rt::kTheta].ka_ks;
  return r;
}

}  // namespace maglev::manipulator
