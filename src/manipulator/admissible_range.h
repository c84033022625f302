#pragma once
/// @file The admissible range of the open product K_a·K_s (SYSTEM.md, "K_a·K_s is not given"):
/// the values for which the published controllers do what the paper says they do. Table 1's PID
/// must stabilise the axis (eq. 2 closed with the PID), and eq. 16 must stabilise the error loop
/// of eq. 9 with the attenuating sign (model.h, HinfSign). Both closed-loop characteristic
/// polynomials are affine in the axis gain g = b·K_a·K_s, p_g(s) = D(s) + g·N(s), so the stable
/// set in g is found on that one-parameter family by the Routh–Hurwitz test (lti::is_hurwitz) and
/// bisection of its boundaries to machine precision.
#include <vector>

#include "manipulator/config.h"
#include "manipulator/model.h"

namespace maglev::manipulator {

/// Open interval (lo, hi) of gains; hi may be +∞.
struct GainInterval {
  double lo = 0.0;
  double hi = 0.0;
  bool contains(double g) const { return g > lo && g < hi; }
};

/// The g ∈ (g_min, g_max) for which D(s) + g·N(s) is Hurwitz, as disjoint open intervals in
/// increasing order. Method: the test on a logarithmic grid of `grid_points` gains, then each
/// change of the outcome bisected (on log g) until the bracket is below 4 ulp; an interval that
/// reaches g_min or g_max keeps that end. A stable window narrower than the grid spacing
/// (×(g_max/g_min)^(1/grid_points)) can be missed; the defaults give 0.5 % spacing.
std::vector<GainInterval> stable_gain_set(const lti::Polynomial& D, const lti::Polynomial& N,
                                          double g_min = 1e-2, double g_max = 1e7,
                                          int grid_points = 4000);

/// Intersection of two sorted interval lists.
std::vector<GainInterval> intersect(const std::vector<GainInterval>& a,
                                    const std::vector<GainInterval>& b);
/// Every interval divided by k > 0 (g → K_a·K_s = g/b).
std::vector<GainInterval> scaled(const std::vector<GainInterval>& a, double k);

/// One axis: stable sets in g and the admissible set of K_a·K_s.
struct AxisAdmissibleRange {
  int axis = 0;
  double k_f = 0.0;                             ///< b of the axis, g = b·K_a·K_s
  std::vector<GainInterval> pid_g;              ///< g for which the configured PID stabilises
  bool has_published_hinf = false;              ///< x, y, θ
  std::vector<GainInterval> hinf_g;             ///< eq. 16, attenuating sign (the choice)
  std::vector<GainInterval> hinf_g_amplifying;  ///< eq. 16, the opposite sign, for the record
  std::vector<GainInterval> g;                  ///< pid_g ∩ hinf_g (pid_g where no eq. 16)
  std::vector<GainInterval> ka_ks;              ///< g / b
};

/// The admissible ranges of the configuration: per axis, and the intersection over x and y
/// (one translational sensor/amplifier type) and θ alone.
struct AdmissibleRanges {
  std::array<AxisAdmissibleRange, kAxes> axes;
  std::vector<GainInterval> ka_ks_xy;     ///< x ∩ y
  std::vector<GainInterval> ka_ks_theta;  ///< θ
};

/// Computes the ranges for the PID gains (with their derivative filters) and reference model of
/// `config` and eq. 16. SYSTEM.md's numbers at the defaults: PID stabilises x for g > ≈743
/// (y ≈718, θ ≈374), eq. 16 for g < ≈4254 (y ≈3925, θ ≈2337): K_a·K_s ∈ ≈[342, 1869] on x, y
/// and ≈[17, 105] on θ.
AdmissibleRanges admissible_ranges(const ManipulatorModel& model, const ControllerConfig& config);

/// Geometric middle √(lo·hi) of a finite interval.
double geometric_middle(const GainInterval& i);

}  // namespace maglev::manipulator
