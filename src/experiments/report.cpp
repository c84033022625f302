#include "experiments/report.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "experiments/reproduce.h"
#include "manipulator/admissible_range.h"

namespace maglev::experiments {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool has(const ExperimentConfig& e, const std::string& c) {
  for (const auto& x : e.controllers)
    if (x == c) return true;
  return false;
}

std::string fmt(double v, int prec = 3) {
  if (!std::isfinite(v)) return "—";
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(prec);
  os << v;
  return os.str();
}

}  // namespace

PidOnTruePlant pid_on_true_plant(const Configuration& cfg, double ka_ks_xy, double deviation) {
  // The sweep point's configuration (configuration_for), and its true x, y axes as the
  // simulator's true plant has them (sim/true_plant.h: K_true = (1 + ε_K) K_M, C_true =
  // (1 + ε_C) C_M, B_true = (1 + ε_B) K_F).
  RunCase point;
  point.ka_ks_xy = ka_ks_xy;
  point.model_error = deviation;
  const Configuration c = configuration_for(cfg, point);
  manipulator::ManipulatorModel truth = c.model;
  for (int axis : {rt::kX, rt::kY}) {
    auto& a = truth.axes[static_cast<std::size_t>(axis)];
    a.k_m *= 1.0 + c.sim.stiffness_error;
    a.c_m *= 1.0 + c.sim.damping_error;
    a.k_f *= 1.0 + c.sim.force_gain_error;
  }
  const manipulator::AdmissibleRanges ranges =
      manipulator::admissible_ranges(truth, cfg.controller);
  PidOnTruePlant out;
  for (int axis : {rt::kX, rt::kY}) {
    const double g = truth.axes[static_cast<std::size_t>(axis)].gain();
    bool stable = false;
    for (const auto& iv : ranges.axes[static_cast<std::size_t>(axis)].pid_g)
      stable = stable || iv.contains(g);
    if (!stable) return {false, axis, g};
    out.gain = g;
  }
  return out;
}

std::string omega_text(double k) {
  if (std::abs(k - 0.5) < 1e-9) return "π/2";
  if (std::abs(k - 1.0) < 1e-9) return "π";
  std::ostringstream os;
  os << k << "π";
  return os.str();
}

std::vector<Measure> mrhinf_measures(const ExperimentConfig& e) {
  std::vector<Measure> m;
  if (has(e, "mrhinf")) {
    m.push_back({"mrhinf", false, "eq. 16 vs circle"});
    m.push_back({"mrhinf", true, "eq. 16 vs q_m"});
  }
  if (has(e, "mrhinf_preshaped"))
    m.push_back({"mrhinf_preshaped", false, "eq. 16 pre-shaped vs circle"});
  if (has(e, "mrhinf_synth")) {
    m.push_back({"mrhinf_synth", false, "synthesised vs circle"});
    m.push_back({"mrhinf_synth", true, "synthesised vs q_m"});
  }
  return m;
}

double measure_rms(const MatrixResult& r, const Measure& m, int w, bool d, int sweep_point) {
  for (const auto& o : r.runs)
    if (o.run.controller == m.controller && o.run.omega_index == w && o.run.disturbance == d &&
        o.run.sweep_point == sweep_point) {
      if (o.result.tripped) return kNaN;
      if (m.vs_model) return o.has_model ? rms_xy(o.result.vs_model) : kNaN;
      return rms_xy(o.result.vs_path);
    }
  return kNaN;
}

ClaimCheck check_claims(const MatrixResult& r, const Measure& m, int nw, int sp) {
  ClaimCheck c;
  const Measure pid{"pid", false, ""};
  auto ratio = [&](int w, bool d) {
    return measure_rms(r, m, w, d, sp) / measure_rms(r, pid, w, d, sp);
  };
  bool grows = nw > 1;
  for (bool d : {false, true})
    for (int w = 1; w < nw; ++w) {
      const double a = measure_rms(r, m, w - 1, d, sp), b = measure_rms(r, m, w, d, sp);
      if (std::isfinite(a) && std::isfinite(b)) grows = grows && b > a;
    }
  c.grows_with_omega = grows;
  auto in = [](double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; };
  c.undisturbed_ratio = in(ratio(0, false), 0.8, 1.25) && in(ratio(nw - 1, false), 0.6, 0.95);
  c.disturbed_ratio = in(ratio(0, true), 0.8, 1.25) && in(ratio(nw - 1, true), 0.4, 0.8);
  bool growth = true;
  for (int w = 0; w < nw; ++w) {
    const double g = measure_rms(r, m, w, true, sp) / measure_rms(r, m, w, false, sp);
    growth = growth && in(g, 0.95, 1.4);
  }
  c.disturbance_growth = growth;
  c.ratio_falls = ratio(nw - 1, false) < 0.9 * ratio(0, false) &&
                  (!std::isfinite(ratio(0, true)) || ratio(nw - 1, true) < 0.9 * ratio(0, true));
  return c;
}

std::string report_markdown(const Configuration& cfg, const MatrixResult& m,
                            const MatrixResult* sweep, const std::vector<std::string>& figures,
                            const ReportTiming& timing) {
  const ExperimentConfig& e = cfg.experiment;
  const int nw = static_cast<int>(e.omega_over_pi.size());
  const bool both = e.disturbance == "both";
  const std::vector<Measure> measures = mrhinf_measures(e);
  const Measure pid{"pid", false, "PID vs circle"};
  std::ostringstream r;
  r << "# Reproduction of Choi, Kim, Kwak: circle tracking, PID against MR-H∞\n\n"
    << "Produced by `maglev reproduce` from " << cfg.source
    << " (the full configuration used is `config_used.toml`, every number is in `results.json`, "
       "every run's time series in `runs/*.csv`). The same configuration gives the same numbers "
       "on every run: all randomness comes from the seeded streams listed in `results.json`.\n\n";

  r << "## What was run\n\n"
    << "Circles of radius " << e.radius_m * 1e3 << " mm in x–y at ω = ";
  for (int w = 0; w < nw; ++w)
    r << (w ? ", " : "") << omega_text(e.omega_over_pi[static_cast<std::size_t>(w)]);
  r << " rad/s (PAPER section 4), the levitation axes z, ψ, φ regulated at 0, for the controllers "
    << "`pid` (Table 1), `mrhinf` (MRC eq. 8 + published eq. 16), `mrhinf_preshaped` (the same "
       "with "
       "the reference pre-shaped, r = p + (2ζ/ωn)ṗ + p̈/ωn²) and `mrhinf_synth` (MRC + our H∞ "
       "synthesis from eq. 15's weights), each "
    << (e.disturbance == "both" ? "without and with"
        : e.disturbance == "on" ? "with"
                                : "without")
    << " the string disturbance. Sample rate " << cfg.controller.sample_rate_hz
    << " Hz. The radius is blended in over " << e.ramp_s << " s; the first " << e.transient_s
    << " s are the start-up transient and are left out; errors are then measured over " << e.periods
    << " whole circle periods. Errors are taken on the true position (without the sensor noise). "
    << "The scalar RMS compared below is √((RMS e_x² + RMS e_y²)/2) (per-axis RMS in "
       "`results.json`).\n\n";

  // --- The comparison with the paper ---
  r << "## Our ratios beside the paper's\n\n"
    << "The paper's claims (read from its text; its plots are lost): RMS error grows with ω for "
       "both controllers; without disturbance MR-H∞'s RMS goes from about equal to PID's (slow) to "
       "about 80 % of it (fast); with the disturbance from about equal to about 60 %; disturbed / "
       "undisturbed RMS is 1–1.3 for MR-H∞ and 1–1.6 for PID.\n\n";
  for (bool d : {false, true}) {
    if ((d && e.disturbance == "off") || (!d && e.disturbance == "on")) continue;
    r << "### MR-H∞ / PID RMS, " << (d ? "with" : "without")
      << " disturbance\n\n| ω (rad/s) | paper | PID RMS (µm) |";
    for (const auto& ms : measures) r << " " << ms.label << " |";
    r << "\n|---|---|---|";
    for (std::size_t k = 0; k < measures.size(); ++k) r << "---|";
    r << "\n";
    for (int w = 0; w < nw; ++w) {
      const std::string paper = w == 0 ? "≈1" : w == nw - 1 ? (d ? "≈0.6" : "≈0.8") : "between";
      const double p = measure_rms(m, pid, w, d);
      r << "| " << omega_text(e.omega_over_pi[static_cast<std::size_t>(w)]) << " | " << paper
        << " | " << fmt(p * 1e6) << " |";
      for (const auto& ms : measures) r << " " << fmt(measure_rms(m, ms, w, d) / p, 2) << " |";
      r << "\n";
    }
    r << "\n";
  }
  if (both) {
    r << "### Disturbed / undisturbed RMS\n\n| ω (rad/s) | paper PID | PID |";
    for (const auto& ms : measures) r << " " << ms.label << " |";
    r << " paper MR-H∞ |\n|---|---|---|";
    for (std::size_t k = 0; k < measures.size(); ++k) r << "---|";
    r << "---|\n";
    for (int w = 0; w < nw; ++w) {
      r << "| " << omega_text(e.omega_over_pi[static_cast<std::size_t>(w)]) << " | 1–1.6 | "
        << fmt(measure_rms(m, pid, w, true) / measure_rms(m, pid, w, false), 2) << " |";
      for (const auto& ms : measures)
        r << " " << fmt(measure_rms(m, ms, w, true) / measure_rms(m, ms, w, false), 2) << " |";
      r << " 1–1.3 |\n";
    }
    r << "\n";
  }

  // --- Which error the claims match ---
  r << "## Which MR-H∞ error the paper's claims match\n\n"
    << "Each MR-H∞ error measure against the four claims (✓ holds, ✗ does not). Tolerances: "
       "ratio ≈1 means 0.8–1.25; ≈0.8 means 0.6–0.95; ≈0.6 means 0.4–0.8; MR-H∞ disturbed / "
       "undisturbed within 0.95–1.4 at every ω.\n\n"
    << "| measure | RMS grows with ω | ratio to PID falls with ω | ≈1 → ≈0.8 undisturbed | ≈1 → "
       "≈0.6 disturbed | disturbed/undisturbed 1–1.3 | score |\n"
    << "|---|---|---|---|---|---|---|\n";
  for (const auto& ms : measures) {
    const ClaimCheck c = check_claims(m, ms, nw);
    auto mark = [](bool b) { return b ? "✓" : "✗"; };
    r << "| " << ms.label << " | " << mark(c.grows_with_omega) << " | " << mark(c.ratio_falls)
      << " | " << mark(c.undisturbed_ratio) << " | " << mark(c.disturbed_ratio) << " | "
      << mark(c.disturbance_growth) << " | " << c.score() << "/5 |\n";
  }
  bool pid_growth = both;
  for (int w = 0; w < nw && both; ++w) {
    const double g = measure_rms(m, pid, w, true) / measure_rms(m, pid, w, false);
    pid_growth = pid_growth && std::isfinite(g) && g >= 0.95 && g <= 1.7;
  }
  r << "\nPID's own disturbed/undisturbed ratio within the paper's 1–1.6 (0.95–1.7 allowed) at "
       "every ω: "
    << (pid_growth ? "✓" : "✗") << ".\n\n";
  // Which measure has the paper's shape. The count above weighs the absolute "RMS grows with ω"
  // as much as the shape of the ratio, and an error dominated by the reference model's lag grows
  // with ω for the wrong reason; so the choice below is by the shape alone: among the measures
  // whose ratio to PID falls with ω, the one whose slow-end ratio is nearest the paper's ≈1.
  const Measure* shaped = nullptr;
  double shaped_distance = std::numeric_limits<double>::infinity();
  std::vector<std::string> falling;
  for (const auto& ms : measures) {
    if (!check_claims(m, ms, nw).ratio_falls) continue;
    falling.push_back(ms.label);
    double dist = 0;
    for (bool d : {false, true}) {
      const double slow = measure_rms(m, ms, 0, d) / measure_rms(m, pid, 0, d);
      if (std::isfinite(slow)) dist += std::abs(std::log(slow));
    }
    if (dist < shaped_distance) shaped_distance = dist, shaped = &ms;
  }
  r << "**Which error has the paper's shape** (ratio ≈1 when slow, falling when fast). Measures "
       "whose ratio to PID falls with ω: ";
  for (std::size_t k = 0; k < falling.size(); ++k) r << (k ? ", " : "") << falling[k];
  if (falling.empty()) r << "none";
  r << ". ";
  if (shaped != nullptr) {
    auto ratio = [&](int w, bool d) {
      return measure_rms(m, *shaped, w, d) / measure_rms(m, pid, w, d);
    };
    r << "Of these, the one nearest the paper's ≈1 at the slowest ω is **" << shaped->label
      << "**: " << fmt(ratio(0, false), 2) << " → " << fmt(ratio(nw - 1, false), 2)
      << " without disturbance (paper ≈1 → ≈0.8)";
    if (both)
      r << ", " << fmt(ratio(0, true), 2) << " → " << fmt(ratio(nw - 1, true), 2)
        << " with it (paper ≈1 → ≈0.6)";
    r << ". ";
  }
  r << "Against the commanded circle without pre-shaping, MR-H∞'s error is dominated by the "
       "reference model's own lag |1 − M(jω)|·r (SYSTEM.md), which no feedback removes: it grows "
       "with ω (a ✓ in the first column for the wrong reason) and stays several times PID's. The "
       "paper's \"about equal to PID when slow\" can only refer to an error that excludes that "
       "lag: the error against q_m, or the circle error with a pre-shaped reference.";
  if (shaped != nullptr && !check_claims(m, *shaped, nw).grows_with_omega)
    r << " Unlike the paper's, " << shaped->label
      << " does not grow with ω at every step here: the model following is almost exact at "
         "these frequencies, and what remains is set by noise, quantisation and model error.";
  r << "\n\n";

  // --- RMS tables ---
  r << "## RMS and maximum errors (µm)\n\n| controller | ω | disturbance | RMS e_x | RMS e_y | max "
       "|e_x| | max |e_y| | RMS e_x vs q_m | RMS e_y vs q_m | tripped |\n"
    << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& o : m.runs) {
    const auto& s = o.result.vs_path;
    r << "| " << o.run.controller << " | " << omega_text(o.run.omega_rad_s / std::numbers::pi)
      << " | " << (o.run.disturbance ? "on" : "off") << " | " << fmt(s.rms_x * 1e6) << " | "
      << fmt(s.rms_y * 1e6) << " | " << fmt(s.max_x * 1e6) << " | " << fmt(s.max_y * 1e6) << " | "
      << (o.has_model ? fmt(o.result.vs_model.rms_x * 1e6) : "—") << " | "
      << (o.has_model ? fmt(o.result.vs_model.rms_y * 1e6) : "—") << " | "
      << (o.result.tripped ? "**yes**" : "no") << " |\n";
  }
  r << "\n";

  // --- Sweep ---
  if (sweep != nullptr) {
    r << "## Sensitivity: K_a·K_s and the true plant's deviation\n\n"
      << "The same matrix (controllers ";
    for (std::size_t k = 0; k < e.sweep_controllers.size(); ++k)
      r << (k ? ", " : "") << "`" << e.sweep_controllers[k] << "`";
    r << ") at K_a·K_s on x, y ∈ {";
    for (std::size_t k = 0; k < e.sweep_ka_ks.size(); ++k) r << (k ? ", " : "") << e.sweep_ka_ks[k];
    r << "} (inside the admissible ≈[342, 1869] of SYSTEM.md; K_s kept, K_a changed; the "
         "controllers are redesigned for each value, as a designer who knows K_a·K_s would) × "
         "deviation d ∈ {";
    for (std::size_t k = 0; k < e.sweep_model_error.size(); ++k)
      r << (k ? ", " : "") << 100 * e.sweep_model_error[k] << " %";
    r << "} (true stiffness and damping (1 + d)× the model's, force gain (1 − d)×). Ratio MR-H∞ / "
         "PID of "
         "the RMS at the slowest and fastest ω; a ✓ in the claims column when the measure meets "
         "both "
         "ratio claims there.\n\n";
    std::vector<Measure> sm;
    for (const auto& ms : mrhinf_measures(ExperimentConfig{e.sweep_controllers})) sm.push_back(ms);
    r << "The last column is a linear check of the true plant at that point: PID (Table 1) is "
         "stable on the true x and y axes (eq. 2 with the true stiffness, damping and force gain; "
         "the amplifier lag and the cross-coupling left out) only if the true gain "
         "b_true·K_a·K_s lies in PID's stable set (manipulator/admissible_range.h). A point "
         "where it does not is no evidence for or against the paper: PID has no stable loop "
         "there. A ratio shown as — is a run that tripped (safety range exceeded).\n\n";
    r << "| K_a·K_s | deviation | measure | undisturbed slow | undisturbed fast | disturbed slow | "
         "disturbed fast | claims | true plant |\n"
      << "|---|---|---|---|---|---|---|---|---|\n";
    int point = 0;
    for (double g : e.sweep_ka_ks)
      for (double d : e.sweep_model_error) {
        const PidOnTruePlant truth = pid_on_true_plant(cfg, g, d);
        const std::string verdict =
            truth.stable ? "PID stable"
                         : std::string("**PID unstable on the true ") +
                               std::string(manipulator::axis_name(truth.failing_axis)) +
                               " axis** (g_true = " + fmt(truth.gain, 0) + ")";
        for (const auto& ms : sm) {
          auto ratio = [&](int w, bool dist) {
            return measure_rms(*sweep, ms, w, dist, point) /
                   measure_rms(*sweep, pid, w, dist, point);
          };
          const ClaimCheck c = check_claims(*sweep, ms, nw, point);
          r << "| " << g << " | " << 100 * d << " % | " << ms.label << " | "
            << fmt(ratio(0, false), 2) << " | " << fmt(ratio(nw - 1, false), 2) << " | "
            << fmt(ratio(0, true), 2) << " | " << fmt(ratio(nw - 1, true), 2) << " | "
            << (c.undisturbed_ratio && c.disturbed_ratio ? "✓" : "✗") << " | " << verdict << " |\n";
        }
        ++point;
      }
    r << "\n";
  }

  // --- Modelling assumptions ---
  const auto& s = cfg.sim;
  const auto& dcfg = cfg.disturbance;
  r << "## Modelling assumptions (every one; values from `config_used.toml`)\n\n"
    << "**Design model** (PAPER eq. 1–3, `[model]`): per axis q̈ + a1 q̇ + a0 q = b·i with C_M, K_M, "
       "K_F as "
       "printed; C_M's lost φ entry taken as ψ's (see docs/manipulator.md); K_a, K_s per axis:";
  for (int i = 0; i < rt::kAxes; ++i) {
    const auto& a = cfg.model.axes[static_cast<std::size_t>(i)];
    r << (i ? ";" : "") << " " << manipulator::axis_name(i) << " K_a = " << a.k_a
      << " A/V, K_s = " << a.k_s << (i < 3 ? " V/m" : " V/rad") << " (K_a·K_s = " << a.ka_ks()
      << ")";
  }
  r << ".\n\n**Controllers** (`[controller]`): sample rate " << cfg.controller.sample_rate_hz
    << " Hz, discretisation " << manipulator::to_string(cfg.controller.discretization)
    << ", reference model ωn = " << cfg.controller.reference_model.omega_n[0]
    << " rad/s, ζ = " << cfg.controller.reference_model.zeta[0] << ", velocity estimator "
    << manipulator::to_string(cfg.controller.estimator.kind) << ", output limit ±"
    << cfg.controller.output_limit_v
    << " V, H∞ sign u_h = K(q_p − q_m) (attenuating, SYSTEM.md).\n\n"
    << "**The true plant** (`[sim]`), what the design model leaves out:\n\n"
    << "| what | value | reasoning |\n|---|---|---|\n"
    << "| stiffness error ε_K | " << s.stiffness_error
    << " | K_true = (1+ε_K)·K_M: identified from step responses (PAPER), ±10 % is the typical "
       "identification error; +10 % with −10 % force gain is SYSTEM.md's \"10 % model error\" "
       "check |\n"
    << "| damping error ε_C | " << s.damping_error
    << " | C_true = (1+ε_C)·C_M; small damping values are the least certain |\n"
    << "| force-gain error ε_B | " << s.force_gain_error << " | B_true = (1+ε_B)·K_F |\n"
    << "| cross-coupling | " << s.cross_coupling
    << " | each current adds this fraction of the receiving axis's force gain to the five other "
       "axes (16 actuator pairs mapped to 6 axes; the paper assumes decoupled axes) |\n"
    << "| amplifier bandwidth | " << s.amplifier_bandwidth_hz
    << " Hz | first-order current lag, 1–5 kHz typical for maglev stages (SYSTEM.md) |\n"
    << "| command saturation | ±" << s.command_limit_v << " V | DAC / amplifier input range |\n"
    << "| gap dependence | g0 = " << s.gap_nominal_m * 1e3 << " mm, n = " << s.gap_force_exponent
    << ", lever " << s.lever_arm_m * 1e3
    << " mm | force per ampere ∝ gap^−n for each pair of a push-pull couple: gain ½[(1−δ/g0)^−n + "
       "(1+δ/g0)^−n], +1.1 % at 0.3 mm |\n"
    << "| sensor noise | σ = " << s.sensor_noise_m * 1e6 << " µm, " << s.sensor_noise_rad * 1e6
    << " µrad | white PSD noise per sample, SYSTEM.md's 0.05–0.5 µm |\n"
    << "| ADC | " << s.adc_bits << " bit over ±" << s.adc_full_scale_v << " V | "
    << 2 * s.adc_full_scale_v / std::ldexp(1.0, s.adc_bits) / cfg.model.axes[0].k_s * 1e9
    << " nm per count on x |\n"
    << "| computation delay | " << s.computation_delay_samples << " sample(s) in the simulator + "
    << cfg.controller.internal_delay_samples
    << " in the controller | exactly one in total, zero-order hold on the output |\n"
    << "| integration | exact zoh of the linear part; " << s.substeps
    << " sub-steps for the nonlinear terms | < 1 nm against 32 sub-steps (tested) |\n"
    << "| seed | " << s.seed << " | every run's stream derived from it and its scenario |\n\n"
    << "**The disturbance** (`[disturbance]`, PAPER Fig. 6): " << dcfg.strings
    << " elastic strings from anchors " << dcfg.anchor_height_m * 1e3
    << " mm above the ring plane at radius " << dcfg.anchor_radius_m * 1e3
    << " mm to a ring of radius " << dcfg.ring_radius_m * 1e3
    << " mm on the manipulator; each pulls along its "
       "direction with k(L − L0) + c·L̇ when stretched and nothing when slack (it never pushes); k "
       "= "
    << dcfg.stiffness_n_per_m << " N/m, c = " << dcfg.damping_ns_per_m << " N·s/m, stretch at rest "
    << dcfg.pretension_m * 1e3
    << " mm (so the 0.3 mm circle slackens the strings in turn: the forces are "
       "periodic but strongly non-sinusoidal); irregularity: stiffness varies by ±"
    << 100 * dcfg.stiffness_variation << " % (correlation " << dcfg.stiffness_correlation_s
    << " s) and rest length by " << dcfg.rest_length_variation_m * 1e6 << " µm (correlation "
    << dcfg.rest_length_correlation_s << " s), seeded Ornstein–Uhlenbeck processes; mass "
    << dcfg.mass_kg << " kg, inertia " << dcfg.inertia_kgm2
    << " kg·m² turn forces into eq. 1's accelerations. "
       "The paper gives no numbers for its strings: these are a rubber-band-like choice that makes "
       "the disturbance visible (a few percent of the control force), not fitted to the paper's "
       "ratios.\n\n";

  // --- Discussion ---
  r << "## Discussion: what matches and what does not\n\n";
  auto ratio_of = [&](const Measure& ms, int w, bool d) {
    return measure_rms(m, ms, w, d) / measure_rms(m, pid, w, d);
  };
  bool grows_pid = true;
  for (bool d : {false, true})
    for (int w = 1; w < nw; ++w) {
      const double a = measure_rms(m, pid, w - 1, d), b = measure_rms(m, pid, w, d);
      if (std::isfinite(a) && std::isfinite(b)) grows_pid = grows_pid && b > a;
    }
  r << "- **RMS grows with ω** for PID: " << (grows_pid ? "yes" : "no") << ".";
  for (const auto& ms : measures)
    r << " " << ms.label << ": " << (check_claims(m, ms, nw).grows_with_omega ? "yes" : "no")
      << ".";
  r << "\n";
  for (const auto& ms : measures) {
    r << "- **" << ms.label << "** / PID: " << fmt(ratio_of(ms, 0, false), 2) << " → "
      << fmt(ratio_of(ms, nw - 1, false), 2) << " without disturbance (paper ≈1 → ≈0.8)";
    if (both)
      r << ", " << fmt(ratio_of(ms, 0, true), 2) << " → " << fmt(ratio_of(ms, nw - 1, true), 2)
        << " with it (paper ≈1 → ≈0.6)";
    r << ".\n";
  }
  r << "- Why the slow end differs from the fast end: eq. 16 has no integrator, so MR-H∞ leaves a "
       "floor set by "
       "the model error at low speed, while PID's integral removes slow errors; at high speed "
       "PID's error "
       "grows as |S(jω)|·r while MR-H∞'s model following does not depend on a high loop gain. "
       "Which way "
       "the balance tips at each ω depends on the size of the model error and on K_a·K_s: see the "
       "sweep "
       "(`--sweep`) before reading one number as the paper's.\n"
    << "- The disturbance here is a position- and velocity-dependent force locked to the circle "
    << (cfg.disturbance.pretension_m < e.radius_m
            ? "(the strings slacken in turn once per revolution)"
            : "(the strings stay taut on this circle)")
    << " plus a slow random part. Strings are springs as well as forces: stretched little and "
       "stiff, they mostly add stiffness against the planar axes' negative stiffness and can "
       "lower the errors; stretched taut and soft, they mostly pull (docs/experiments.md "
       "compares the default with `config/taut_strings.toml`). The paper's larger benefit for "
       "MR-H∞ under disturbance is reproduced only if the tables above say so, and we make no "
       "claim beyond them.\n"
    << "- The velocity estimate for eq. 8 matters as much as the controller: SYSTEM.md's small "
       "linear check (10 % model error, no noise) is reproduced with a model-free estimate (the "
       "filtered difference: MR-H∞ pre-shaped 2.90 → 3.23 µm against its 2.9 → 3.3), while the "
       "model-based Kalman estimate, which believes the design model, raises the floor to 3.58 → "
       "4.13 µm (the test `Matrix.SystemMdSmallIndependentCheck`). This report's runs use the "
       "configured estimator (`"
    << manipulator::to_string(cfg.controller.estimator.kind) << "`).\n"
    << "- What we cannot reproduce: the paper's plots are missing, its strings, K_a·K_s, sample "
       "rate and "
       "velocity estimator are not given, and eq. 16 is rounded to two digits. Every such choice "
       "is a named "
       "parameter above; the numbers move with them (sweep).\n\n";

  // --- Figures ---
  if (!figures.empty()) {
    r << "## Figures\n\n"
      << "- `errors_time_undisturbed` / `errors_time_disturbed` — like the paper's Fig. 3/4 and "
         "7/8: e_x, e_y "
         "against time at each ω after the transient, PID and MR-H∞ (pre-shaped, against the "
         "circle) and "
         "MR-H∞ eq. 16 against q_m. Time series decimated to ≤ 2500 points per curve for "
         "plotting.\n"
      << "- `rms_vs_omega` — like Fig. 5, 9, 10: RMS against ω without and with disturbance, and "
         "their ratio.\n"
      << "- `bode_controllers` — eq. 16 against the synthesised H∞ controller (x axis).\n"
      << "- `weights` — W_1, W_2 of eq. 15.\n"
      << "- `sensitivities` — S and T of the MR-H∞ error loop (eq. 9) and S of the PID loop (x "
         "axis, continuous).\n";
    if (sweep != nullptr)
      r << "- `sweep_ratios` — MR-H∞/PID RMS ratio against ω across K_a·K_s and the model "
           "deviation.\n";
    r << "\n";
    for (const auto& f : figures)
      if (f.size() > 4 && f.substr(f.size() - 4) == ".png")
        r << "![" << f << "](figures/" << f << ")\n\n";
  }

  // --- Timing ---
  r << "## Timing (this machine; varies with load, the numbers above do not)\n\n"
    << "- " << m.runs.size() + (sweep ? sweep->runs.size() : 0) << " runs, " << timing.steps
    << " controller steps on " << timing.workers << " worker threads: simulation "
    << fmt(timing.simulation_wall_s, 2) << " s wall, " << fmt(timing.steps_per_s_per_core / 1e6, 2)
    << " M controller-steps per second per core (sensor, controller "
       "step, actuator, plant and disturbance included).\n"
    << "- Whole reproduction up to this report (runs, CSV, figures): " << fmt(timing.wall_s, 2)
    << " s wall.\n"
    << "- CSV time series: one row every " << e.record_every << " samples ("
    << cfg.controller.sample_rate_hz / e.record_every
    << " Hz), columns in SI units (s, m, rad, V, N).\n";
  return r.str();
}

}  // namespace maglev::experiments
