#pragma once
/// @file report.md of `maglev reproduce`: our ratios beside the paper's claims (PAPER section 4),
/// the RMS tables, which MR-H∞ error the claims match, every modelling assumption, the sweep,
/// the figures and the timing.
#include <string>
#include <vector>

#include "experiments/config.h"
#include "experiments/matrix.h"

namespace maglev::experiments {

struct ReportTiming {
  double wall_s = 0;             ///< runs + files + figures, up to the report
  double simulation_wall_s = 0;  ///< the runs
  std::int64_t steps = 0;
  double steps_per_s_per_core = 0;
  int workers = 1;
};

/// One error measure of the comparison: a controller's error against the circle or against
/// its reference-model trajectory.
struct Measure {
  std::string controller;
  bool vs_model = false;
  std::string label;  ///< as printed in the tables
};
/// The baseline's measure (manipulator/controller_kinds.h: the paper's PID against the circle).
Measure baseline_measure();
/// The measures compared with the baseline, in the order of `controllers`: each non-baseline
/// kind against the circle and, when its row says compared_vs_model, against q_m (the
/// defaults: eq. 16 vs circle, eq. 16 vs q_m, eq. 16 pre-shaped vs circle, synthesised vs
/// circle, synthesised vs q_m).
std::vector<Measure> compared_measures(const std::vector<std::string>& controllers);

/// Whether Table 1's PID has a stable loop on the true x and y axes of a sweep point (K_a·K_s on
/// x, y; true stiffness and damping (1 + d)×, force gain (1 − d)×, as configuration_for): eq. 2
/// with the true parameters closed by the configured PID (Routh–Hurwitz on the affine family,
/// manipulator/admissible_range.h); the amplifier lag and the cross-coupling are left out.
struct PidOnTruePlant {
  bool stable = true;
  int failing_axis = -1;  ///< the first of x, y without a stable loop
  double gain = 0;        ///< g_true = b_true·K_a·K_s of that axis (of y when stable)
};
PidOnTruePlant pid_on_true_plant(const Configuration& config, double ka_ks_xy, double deviation);

/// ω/π as the paper writes the speed: 0.5 → "π/2", 1 → "π", 4 → "4π".
std::string omega_text(double omega_over_pi);

/// RMS (√((x²+y²)/2), m) of `m` at speed index w, disturbance d; NaN when not run.
double measure_rms(const MatrixResult& r, const Measure& m, int w, bool d, int sweep_point = -1);

/// How well a measure matches the paper's four claims (the report's verdict table).
struct ClaimCheck {
  bool grows_with_omega = false;   ///< RMS increases with ω (both disturbance cases)
  bool undisturbed_ratio = false;  ///< ratio to PID ≈1 slow (0.8–1.25), ≈0.8 fast (0.6–0.95)
  bool disturbed_ratio = false;    ///< ≈1 slow (0.8–1.25), ≈0.6 fast (0.4–0.8)
  bool disturbance_growth = false;  ///< disturbed/undisturbed within 0.95–1.4 at every ω
  bool ratio_falls = false;         ///< ratio to PID falls from slowest to fastest ω (both cases)
  int score() const {
    return grows_with_omega + undisturbed_ratio + disturbed_ratio + disturbance_growth +
           ratio_falls;
  }
};
ClaimCheck check_claims(const MatrixResult& r, const Measure& m, int n_omega, int sweep_point = -1);

std::string report_markdown(const Configuration& config, const MatrixResult& matrix,
                            const MatrixResult* sweep, const std::vector<std::string>& figures,
                            const ReportTiming& timing);

}  // namespace maglev::experiments
