#include "experiments/figures.h"

#include <cmath>
#include <complex>
#include <numbers>
#include <sstream>

#include "experiments/plot.h"
#include "experiments/report.h"
#include "lti/frequency_response.h"
#include "lti/transfer_function.h"
#include "manipulator/design.h"
#include "manipulator/model.h"

namespace maglev::experiments {

namespace {

using cplx = std::complex<double>;

std::string fmt_percent(double fraction) {
  std::ostringstream os;
  os << 100 * fraction << " %";
  return os.str();
}

std::string omega_label(double w) { return "ω = " + omega_text(w / std::numbers::pi) + " rad/s"; }

const RunOutcome* find_run(const MatrixResult& m, const std::string& c, int w, bool d) {
  for (const auto& o : m.runs)
    if (o.run.controller == c && o.run.omega_index == w && o.run.disturbance == d) return &o;
  return nullptr;
}

/// Error series (µm) of a run from the statistics window on, decimated to ≤ 2500 points.
Series error_series(const RunOutcome& o, int column, const std::string& label, int color,
                    LineStyle style) {
  Series s;
  s.label = label;
  s.color = color;
  s.style = style;
  const auto rows = o.result.rows();
  const std::size_t step = static_cast<std::size_t>(std::max<std::int64_t>(1, rows / 2500));
  for (std::int64_t k = 0; k < rows; k += static_cast<std::int64_t>(step)) {
    const double* row = &o.result.trace[static_cast<std::size_t>(k * sim::kTraceColumns)];
    if (row[sim::kTime] < o.measured_from_s) continue;
    s.x.push_back(row[sim::kTime]);
    s.y.push_back(row[column] * 1e6);
  }
  return s;
}

void error_time_figure(const Configuration& cfg, const MatrixResult& m, bool dist,
                       const std::string& stem) {
  const auto& e = cfg.experiment;
  Figure f;
  f.rows = static_cast<int>(e.omega_over_pi.size());
  f.cols = 2;
  f.height_px = 330 * f.rows + 100;
  for (int w = 0; w < f.rows; ++w) {
    for (int axis = 0; axis < 2; ++axis) {
      Panel p;
      p.xlabel = "t (s)";
      p.ylabel = axis == 0 ? "e#dx#u (µm)" : "e#dy#u (µm)";
      p.title = omega_label(e.omega_over_pi[static_cast<std::size_t>(w)] * std::numbers::pi) +
                (dist ? ", with disturbance" : ", no disturbance");
      const int col = axis == 0 ? sim::kErrX : sim::kErrY;
      const int mcol = axis == 0 ? sim::kModelErrX : sim::kModelErrY;
      if (const auto* o = find_run(m, "pid", w, dist))
        p.series.push_back(error_series(*o, col, "PID vs circle", 1, LineStyle::kSolid));
      if (const auto* o = find_run(m, "mrhinf_preshaped", w, dist))
        p.series.push_back(
            error_series(*o, col, "MR-H∞ eq.16, pre-shaped, vs circle", 3, LineStyle::kSolid));
      if (const auto* o = find_run(m, "mrhinf", w, dist))
        p.series.push_back(error_series(*o, mcol, "MR-H∞ eq.16 vs q_m", 2, LineStyle::kSolid));
      p.legend = (w == 0 && axis == 0);
      f.panels.push_back(std::move(p));
    }
  }
  draw_figure(f, stem);
}

void rms_figure(const Configuration& cfg, const MatrixResult& m, const std::string& stem) {
  const auto& e = cfg.experiment;
  const int nw = static_cast<int>(e.omega_over_pi.size());
  std::vector<double> omegas;
  for (double k : e.omega_over_pi) omegas.push_back(k * std::numbers::pi);
  std::vector<Measure> measures{{"pid", false, "PID vs circle"}};
  for (const auto& mm : mrhinf_measures(e)) measures.push_back(mm);
  const int colors[] = {1, 7, 2, 3, 4, 6, 5};
  Figure f;  // 2×2: the three panels and their shared legend in the fourth cell
  f.rows = 2;
  f.cols = 2;
  f.width_px = 1400;
  f.height_px = 1100;
  const char* titles[] = {"no disturbance (cf. Fig. 5)", "with disturbance (cf. Fig. 9)",
                          "disturbed/undisturbed (cf. Fig. 10)"};
  for (int panel = 0; panel < 3; ++panel) {
    Panel p;
    p.title = titles[panel];
    p.xlabel = "ω (rad/s)";
    p.ylabel = panel < 2 ? "RMS error (µm)" : "RMS ratio";
    p.log_x = true;
    p.log_y = panel < 2;
    for (std::size_t w = 0; w < omegas.size(); ++w)
      p.x_ticks.emplace_back(omegas[w], omega_text(e.omega_over_pi[w]));
    for (std::size_t k = 0; k < measures.size(); ++k) {
      Series s;
      s.label = measures[k].label;
      s.color = colors[k % 7];
      s.markers = true;
      s.style = measures[k].vs_model ? LineStyle::kDashed : LineStyle::kSolid;
      for (int w = 0; w < nw; ++w) {
        const double u = measure_rms(m, measures[k], w, false);
        const double d = measure_rms(m, measures[k], w, true);
        const double v = panel == 0 ? u * 1e6 : panel == 1 ? d * 1e6 : d / u;
        if (std::isfinite(v)) {
          s.x.push_back(omegas[static_cast<std::size_t>(w)]);
          s.y.push_back(v);
        }
      }
      if (!s.x.empty()) p.series.push_back(std::move(s));
    }
    p.legend = false;
    f.panels.push_back(std::move(p));
  }
  Panel legend = f.panels.front();  // six series: inside a panel the legend would hide points
  legend.legend_only = true;
  f.panels.push_back(std::move(legend));
  draw_figure(f, stem);
}

/// |G|, ∠G of a list of frequency functions.
void bode_figure(const std::string& title,
                 const std::vector<std::pair<std::string, std::function<cplx(double)>>>& fns,
                 const std::string& stem, double wmin, double wmax, const std::string& ylabel) {
  Figure f;
  f.rows = 2;
  f.cols = 1;
  f.width_px = 1200;
  f.height_px = 1000;
  Panel mag, ph;
  mag.title = title;
  mag.xlabel = "ω (rad/s)";
  mag.ylabel = ylabel;
  mag.log_x = true;
  ph.title = "phase";
  ph.xlabel = "ω (rad/s)";
  ph.ylabel = "phase (deg)";
  ph.log_x = true;
  ph.legend = false;
  const int colors[] = {2, 3, 1, 4, 6, 5};
  int idx = 0;
  for (const auto& [label, fn] : fns) {
    Series a, b;
    a.label = b.label = label;
    a.color = b.color = colors[idx % 6];
    a.style = b.style = idx >= 2 ? LineStyle::kDashed : LineStyle::kSolid;
    double prev = 0;
    for (int k = 0; k < 400; ++k) {
      const double w = wmin * std::pow(wmax / wmin, k / 399.0);
      const cplx g = fn(w);
      double phase = std::arg(g) * 180.0 / std::numbers::pi;
      if (k > 0) {
        while (phase - prev > 180) phase -= 360;
        while (phase - prev < -180) phase += 360;
      }
      prev = phase;
      a.x.push_back(w);
      a.y.push_back(20 * std::log10(std::abs(g)));
      b.x.push_back(w);
      b.y.push_back(phase);
    }
    mag.series.push_back(std::move(a));
    ph.series.push_back(std::move(b));
    ++idx;
  }
  f.panels = {mag, ph};
  draw_figure(f, stem);
}

std::function<cplx(double)> ss_response(const lti::StateSpace& k) {
  return [k](double w) { return lti::evaluate(k, cplx(0, w))(0, 0); };
}

void sweep_figure(const Configuration& cfg, const MatrixResult& s, const std::string& stem) {
  const auto& e = cfg.experiment;
  const int nw = static_cast<int>(e.omega_over_pi.size());
  Figure f;  // one panel per K_a·K_s and a cell for the shared legend, two columns
  const int cells = static_cast<int>(e.sweep_ka_ks.size()) + 1;
  f.cols = 2;
  f.rows = (cells + 1) / 2;
  f.width_px = 1400;
  f.height_px = 520 * f.rows;
  Measure best{"mrhinf_preshaped", false, "pre-shaped"};
  bool have = false;
  for (const auto& c : e.sweep_controllers) have = have || c == "mrhinf_preshaped";
  if (!have) best = {"mrhinf", true, "vs q_m"};
  const Measure pid{"pid", false, "PID"};
  const int colors[] = {2, 3, 4, 6, 5, 1};
  int point = 0;
  for (std::size_t g = 0; g < e.sweep_ka_ks.size(); ++g) {
    Panel p;
    std::ostringstream t;
    t << "K#da#uK#ds#u = " << e.sweep_ka_ks[g];
    std::string unstable;
    for (double dev : e.sweep_model_error)
      if (!pid_on_true_plant(cfg, e.sweep_ka_ks[g], dev).stable)
        unstable += (unstable.empty() ? "" : ", ") + fmt_percent(dev);
    if (!unstable.empty()) t << " (PID unstable at " << unstable << ")";
    p.title = t.str();
    p.xlabel = "ω (rad/s)";
    p.ylabel = "RMS ratio MR-H∞ (" + best.label + ") / PID";
    p.log_x = true;
    for (double k : e.omega_over_pi) p.x_ticks.emplace_back(k * std::numbers::pi, omega_text(k));
    for (std::size_t d = 0; d < e.sweep_model_error.size(); ++d, ++point) {
      for (bool dist : {false, true}) {
        Series sr;
        std::ostringstream l;
        l << "deviation " << 100 * e.sweep_model_error[d] << " %" << (dist ? ", disturbed" : "");
        sr.label = l.str();
        sr.color = colors[d % 6];
        sr.style = dist ? LineStyle::kDashed : LineStyle::kSolid;
        sr.markers = true;
        for (int w = 0; w < nw; ++w) {
          const double r =
              measure_rms(s, best, w, dist, point) / measure_rms(s, pid, w, dist, point);
          if (std::isfinite(r)) {
            sr.x.push_back(e.omega_over_pi[static_cast<std::size_t>(w)] * std::numbers::pi);
            sr.y.push_back(r);
          }
        }
        if (!sr.x.empty()) p.series.push_back(std::move(sr));
      }
    }
    p.legend = false;
    f.panels.push_back(std::move(p));
  }
  Panel legend = f.panels.front();
  legend.legend_only = true;
  f.panels.push_back(std::move(legend));
  draw_figure(f, stem);
}

}  // namespace

std::vector<std::string> draw_reproduction_figures(const Configuration& cfg, const MatrixResult& m,
                                                   const MatrixResult* sweep,
                                                   const std::string& dir,
                                                   const std::atomic<bool>* stop) {
  std::vector<std::string> files;
  auto stopped = [&] { return stop != nullptr && stop->load(); };
  auto add = [&](const std::string& stem) {
    files.push_back(stem + ".png");
    files.push_back(stem + ".svg");
  };
  const auto& e = cfg.experiment;
  const bool off = e.disturbance != "on", on = e.disturbance != "off";
  if (off && !stopped()) {
    error_time_figure(cfg, m, false, dir + "/errors_time_undisturbed");
    add("errors_time_undisturbed");
  }
  if (on && !stopped()) {
    error_time_figure(cfg, m, true, dir + "/errors_time_disturbed");
    add("errors_time_disturbed");
  }
  if (!stopped()) {
    rms_figure(cfg, m, dir + "/rms_vs_omega");
    add("rms_vs_omega");
  }
  // Controllers, weights and sensitivities of the x axis (y and θ are alike).
  const auto& axis = cfg.model.axes[rt::kX];
  const double wn = cfg.controller.reference_model.omega_n[rt::kX];
  const double zeta = cfg.controller.reference_model.zeta[rt::kX];
  const manipulator::HinfPart pub =
      manipulator::published_hinf_part(cfg.model, cfg.controller, rt::kX);
  const manipulator::HinfPart syn =
      manipulator::synthesised_hinf_part(cfg.model, cfg.controller, rt::kX);
  if (!stopped()) {
    bode_figure("H∞ controllers of x: K(jω), u#dh#u = K (q#dp#u − q#dm#u)",
                {{"eq. 16 (published)", ss_response(pub.k)},
                 {"synthesised from eq. 15 weights", ss_response(syn.k)}},
                dir + "/bode_controllers", 0.1, 1e6, "|K| (dB)");
    add("bode_controllers");
  }
  if (!stopped()) {
    const auto& W = cfg.controller.weights;
    auto w1 = [W](double w) {
      return W.w1_gain * (cplx(0, w) + W.w1_zero) / (cplx(0, w) + W.w1_pole);
    };
    auto w2 = [W](double w) {
      return W.w2_gain * (cplx(0, w) + W.w2_zero) / (cplx(0, w) + W.w2_pole);
    };
    bode_figure("weights of eq. 15: W#d1#u on the error, W#d2#u on the control",
                {{"W#d1#u(jω)", w1}, {"W#d2#u(jω)", w2}}, dir + "/weights", 1e-3, 1e6, "|W| (dB)");
    add("weights");
  }
  if (!stopped()) {
    const auto Lp = manipulator::error_loop(axis, wn, zeta, pub.k);
    const auto Ls = manipulator::error_loop(axis, wn, zeta, syn.k);
    const lti::TransferFunction pid =
        manipulator::pid_transfer_function(cfg.controller.pid.axes[rt::kX]);
    const double g = axis.gain();
    auto Lpid = [pid, g, axis](double w) {
      const cplx s(0, w);
      return lti::evaluate_polynomial(pid.num(0, 0), s) /
             lti::evaluate_polynomial(pid.den(0, 0), s) * g / (s * s + axis.c_m * s + axis.k_m);
    };
    auto S = [](std::function<cplx(double)> L) {
      return [L](double w) { return 1.0 / (1.0 + L(w)); };
    };
    auto T = [](std::function<cplx(double)> L) {
      return [L](double w) { return L(w) / (1.0 + L(w)); };
    };
    bode_figure("sensitivities of x: S = 1/(1+L) (solid), T = L/(1+L) (dashed)",
                {{"S, MR-H∞ error loop (eq. 9) with eq. 16", S(Lp)},
                 {"S, error loop with synthesised K", S(Ls)},
                 {"T, error loop with eq. 16", T(Lp)},
                 {"S, PID loop (Table 1)", S(Lpid)}},
                dir + "/sensitivities", 0.1, 1e5, "|S|, |T| (dB)");
    add("sensitivities");
  }
  if (sweep != nullptr && !stopped()) {
    sweep_figure(cfg, *sweep, dir + "/sweep_ratios");
    add("sweep_ratios");
  }
  return files;
}

}  // namespace maglev::experiments
