#include "synthesis/hinf_synthesis.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <vector>

#include "core/checks.h"
#include "core/number_text.h"
#include "synthesis/bilinear.h"
#include "synthesis/closed_loop_certificate.h"
#include "synthesis/hinf_gamma_test.h"
#include "synthesis/hinf_normalization.h"

namespace maglev::synthesis {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
// Without a lower bound the downward decade search stops this far below the first feasible γ and
// declares the optimum degenerate (γ_opt = 0) if the controller there certifies it.
constexpr double kDegenerateFloorRatio = 1e-9;
// Upward search: give up this far above the first guess (the assumptions guarantee a feasible γ,
// so reaching it means the computation is not resolving the problem).
constexpr double kUpperSearchRatio = 1e20;
// A closed loop whose H∞ norm is below this fraction of the plant's data norm is zero to working
// accuracy (rounding of the lft's products): the degenerate optimum γ = 0.
constexpr double kZeroClosedLoopRelative = 1e3 * kEps;
// How many times a γ that passed (a)–(d) may fail the closed-loop certificate before the search
// gives up with a numerical failure.
constexpr int kMaxCertificateFailures = 8;
// Accuracy of the closed-loop norm reported (norms::hinf_norm's relative tolerance; its value
// re-read the refined way at the peak, add_closed_loop_norm).
constexpr double kReportedNormTol = 1e-6;
// A controller's own norm as a bound: proved by the level test this far above the computed
// upper end (σ̄ evaluations differ by rounding amplified by the closed loop's conditioning: the
// refined readings of chain60's closed loops next to the optimum agree to ~1e-7).
constexpr double kOwnNormMargin = 1e-6;

// The search state: the largest γ known infeasible (lo), with the condition it failed, and the
// smallest known feasible (hi); the scalar indicators of every test so far (matrices dropped)
// for the secant steps; the feasible tests displaced from hi (ascending from the top of the
// stack), kept to resume from when a certificate fails.
struct Bracket {
  double lo = 0.0;  // 0: none yet
  GammaFailure lo_kind = GammaFailure::kParrott;
  std::optional<GammaTest> hi;
  std::vector<GammaTest> history;
  std::vector<GammaTest> displaced;
  double infeasible = 0.0;  // largest γ that failed (a)–(d), never raised by a certificate failure
};

GammaTest scalars_of(const GammaTest& t) {
  GammaTest s;
  s.gamma = t.gamma;
  s.failure = t.failure;
  s.coupling = t.coupling;
  s.x_axis = t.x_axis;
  s.x_psd = t.x_psd;
  s.y_axis = t.y_axis;
  s.y_psd = t.y_psd;
  return s;
}

class GammaSearch {
 public:
  GammaSearch(const GeneralizedPlant& Pn, const HinfOptions& o) : Pn_(Pn), opt_(o) {}

  GammaTest test(double gamma) {
    ++iterations_;
    GammaTest t = test_gamma(Pn_, gamma);
    if (opt_.on_test) opt_.on_test(t);
    return t;
  }
  int iterations() const { return iterations_; }
  bool budget_left() const { return iterations_ < opt_.max_iterations; }

  static void record(Bracket& b, GammaTest t) {
    b.history.push_back(scalars_of(t));
    if (t.feasible()) {
      if (b.hi && t.gamma >= b.hi->gamma) return;
      if (b.hi) b.displaced.push_back(std::move(*b.hi));
      b.hi = std::move(t);
    } else if (t.gamma >= b.lo) {
      b.infeasible = std::max(b.infeasible, t.gamma);
      b.lo = t.gamma;
      b.lo_kind = t.failure;
    }
  }

  // Next γ inside (lo, hi): a secant step in t = log γ on the indicator of lo's failing
  // condition (hinf_gamma_test.h `indicator`; nearly linear in t near the optimum, so the step
  // converges superlinearly from either side), the geometric midpoint when that root falls
  // outside the bracket or `bisect` is set (Brent's safeguard: after three steps that together
  // did not halve the bracket). Kept at least `margin` inside either end: once the estimate is
  // accurate the next test lands just across the root and the bracket closes.
  double next(const Bracket& b, bool bisect) const {
    const double tl = std::log(b.lo), th = std::log(b.hi->gamma);
    const double width = th - tl;
    double tc = 0.5 * (tl + th);
    const double margin = std::min(0.45 * std::log1p(opt_.tol), 0.5 * width);
    if (!bisect) {
      // p1: the end with the smaller |indicator| (the best estimate so far); p2: the test
      // nearest to it in t (Dekker's previous iterate when the search converges from one side,
      // the other end when it alternates).
      const GammaTest *p1 = nullptr, *p2 = nullptr;
      double a1 = std::numeric_limits<double>::infinity();
      for (const GammaTest& h : b.history) {
        const double a = std::abs(indicator(h, b.lo_kind));
        if ((h.gamma == b.lo || h.gamma == b.hi->gamma) && a < a1) p1 = &h, a1 = a;
      }
      double d2 = std::numeric_limits<double>::infinity();
      for (const GammaTest& h : b.history) {
        if (!p1 || h.gamma == p1->gamma || !std::isfinite(indicator(h, b.lo_kind))) continue;
        const double d = std::abs(std::log(h.gamma / p1->gamma));
        if (d < d2) p2 = &h, d2 = d;
      }
      if (p2) {
        const double t1 = std::log(p1->gamma), t2 = std::log(p2->gamma);
        const double f1 = indicator(*p1, b.lo_kind), f2 = indicator(*p2, b.lo_kind);
        const double r = f1 != f2 ? t1 - f1 * (t1 - t2) / (f1 - f2) : tc;
        if (r > tl && r < th) tc = r;
      }
    }
    return std::exp(std::clamp(tc, tl + margin, th - margin));
  }

 private:
  const GeneralizedPlant& Pn_;
  const HinfOptions& opt_;
  int iterations_ = 0;
};

HinfResult fail(Status s, std::string msg, int iterations = 0) {
  HinfResult r;
  r.status = s;
  r.message = std::move(msg);
  r.iterations = iterations;
  return r;
}

}  // namespace

HinfResult hinf_synthesis(const GeneralizedPlant& P, const HinfOptions& opt) {
  constexpr std::string_view where = "hinf_synthesis";
  demand(opt.tol > 0.0 && opt.tol < 1.0, where, "tol must be in (0, 1)");
  demand(std::isfinite(opt.gmin) && opt.gmin >= 0.0, where, "gmin must be finite and >= 0");
  demand(!(opt.gmax <= opt.gmin) && !std::isnan(opt.gmax), where, "gmax must exceed gmin");
  demand(opt.max_iterations >= 1, where, "max_iterations must be >= 1");

  // 1. Discrete plants through the bilinear map.
  std::optional<GeneralizedPlant> continuous;
  if (P.is_discrete()) {
    auto c = bilinear_to_continuous(P.system());
    if (!c)
      return fail(Status::kNumericalFailure,
                  "the plant has a pole at z = -1, where the bilinear map is undefined");
    continuous.emplace(std::move(*c), P.ny(), P.nu());
  }
  const GeneralizedPlant& Pc = continuous ? *continuous : P;

  // 2–3. Rank assumptions, normalisation (u, y scaled to unit D12/D21, states balanced), then the
  // other assumptions on the normalised plant, where the PBH rank tests are scale-free.
  auto refuse = [&P](const AssumptionReport& a) {
    HinfResult r =
        fail(Status::kAssumptionViolated,
             P.is_discrete() ? a.message + " (of the bilinear-mapped plant)" : a.message);
    r.assumption = a.failed;
    return r;
  };
  if (const AssumptionReport a = check_rank_assumptions(Pc); !a.ok()) return refuse(a);
  const NormalizedPlant N = normalize_plant(Pc, opt.balance);
  if (const AssumptionReport a = check_hinf_assumptions(N.plant); !a.ok()) return refuse(a);
  const double parrott = parrott_bound(N.plant);

  // 4. γ-iteration.
  GammaSearch search(N.plant, opt);
  Bracket b;
  b.lo = std::max(opt.gmin, parrott);
  bool lo_tested = opt.gmin <= parrott;  // the Parrott bound itself is infeasible by (a)
  if (std::isfinite(opt.gmax)) {
    GammaTest t = search.test(opt.gmax);
    if (!t.feasible())
      return fail(Status::kInfeasible,
                  "no gamma <= gmax = " + significant_text(opt.gmax, 10) +
                      " is feasible: at gmax, " + t.message,
                  search.iterations());
    GammaSearch::record(b, std::move(t));
  } else {
    const double first = b.lo > 0.0 ? 2.0 * b.lo : 1.0;
    for (double g = first; !b.hi; g *= 10.0) {
      if (g > first * kUpperSearchRatio || !search.budget_left())
        return fail(Status::kInfeasible,
                    "no feasible gamma found up to " + significant_text(g / 10.0, 10) +
                        " although the assumptions hold (numerically unresolved problem)",
                    search.iterations());
      GammaSearch::record(b, search.test(g));
    }
  }
  b.infeasible = b.lo;  // the Parrott bound (or gmin) is a lower bound
  if (!lo_tested) {     // gmin above the Parrott bound: it may itself be feasible
    GammaTest t = search.test(b.lo);
    if (t.feasible()) {
      GammaSearch::record(b, std::move(t));
      b.lo = b.hi->gamma;  // the answer is gmin itself
    } else {
      GammaSearch::record(b, std::move(t));
    }
  }
  // Without a lower bound: decades downward until infeasible or the degenerate floor.
  bool degenerate_candidate = false;
  if (b.lo == 0.0) {
    const double floor = b.hi->gamma * kDegenerateFloorRatio;
    while (b.lo == 0.0) {
      if (!search.budget_left())
        return fail(Status::kNumericalFailure, "iteration limit reached", search.iterations());
      const double g = b.hi->gamma / 10.0;
      if (g < floor) {
        degenerate_candidate = true;
        break;
      }
      GammaSearch::record(b, search.test(g));
    }
  }

  // Refinement and certification: a γ whose controller fails the certificate becomes the new
  // lower end and the search resumes above it.
  int certificate_failures = 0;
  // The bracket is closed to half the tolerance, leaving the other half for a controller whose
  // certified closed-loop norm, rather than the γ it was computed at, is the bound returned.
  const double tol_log = std::log1p(0.5 * opt.tol);
  std::optional<HinfResult> alternative;  // best bound certified by a controller's own norm
  // Brent's safeguard: a bisection when three steps together did not halve the bracket (never
  // two in a row on that account: a bisection halves it up to rounding).
  bool bisect = false;
  double width_back[2] = {std::numeric_limits<double>::infinity(),
                          std::numeric_limits<double>::infinity()};
  for (;;) {
    while (!degenerate_candidate && b.lo < b.hi->gamma &&
           std::log(b.hi->gamma) - std::log(b.lo) > tol_log) {
      if (!search.budget_left())
        return fail(Status::kNumericalFailure,
                    "iteration limit reached with gamma in [" + significant_text(b.lo, 10) + ", " +
                        significant_text(b.hi->gamma, 10) + "]",
                    search.iterations());
      const double before = std::log(b.hi->gamma) - std::log(b.lo);
      GammaSearch::record(b, search.test(search.next(b, bisect)));
      bisect = !bisect && std::log(b.hi->gamma) - std::log(b.lo) > 0.5 * width_back[1];
      width_back[1] = width_back[0];
      width_back[0] = before;
    }
    // 5. Controllers at hi by both evaluations (descriptor and explicit), transformed back; the
    // one with the smaller ‖A_K‖ is certified first, the other if that fails. Next to the optimum
    // one of them can carry a pole near infinity that the other does not (chain60 of the
    // benchmark: ‖A‖ of the closed loop 3.5e9 against 1.7e5), whose stiff closed loop is both
    // the worse controller and the costlier certificate (refined readings by dense LU).
    const GammaTest& best = *b.hi;
    std::string why;
    std::optional<lti::StateSpace> K;
    std::optional<ClosedLoopCertificate> cert;
    std::optional<lti::StateSpace> candidates[2];
    for (int form = 0; form < 2; ++form) {
      std::optional<lti::StateSpace> K0;
      if (form == 0)
        K0 = central_controller(N.plant, best);
      else
        K0 = central_controller_explicit(N.plant, best);
      if (!K0) continue;
      candidates[form] = recover_controller(N, *K0);
      if (candidates[form] && P.is_discrete())
        candidates[form] = bilinear_to_discrete(*candidates[form], P.Ts());
    }
    if (!candidates[0] && !candidates[1])
      why = "controller not realisable (loop shift ill-posed or pole at s = 1)";
    auto size = [](const std::optional<lti::StateSpace>& k) {
      return k ? k->A().norm() : std::numeric_limits<double>::infinity();
    };
    const int first = size(candidates[1]) < size(candidates[0]) ? 1 : 0;
    for (int form : {first, 1 - first}) {
      if (!candidates[form]) continue;
      std::optional<lti::StateSpace>& Kf = candidates[form];
      // 6. Certificate on the original plant: stable, ‖F_l(P, K)‖∞ < γ by the level test, and
      // the norm (computed for the result) below γ as well: two computations of the peak that
      // fail differently on an ill-conditioned closed loop. The norm also when the level test
      // failed by a σ̄ within tol of γ (the controller's own norm may then end the search as a
      // bound); not when σ̄ was found farther above (random30u: five such failures, each norm on
      // a stiff closed loop as dear as the level test).
      ClosedLoopCertificate c = certify_closed_loop(P, *Kf, best.gamma);
      if (c.stable && (c.below_level || !(c.level_sigma_found > best.gamma * (1.0 + opt.tol))))
        add_closed_loop_norm(c, kReportedNormTol);
      std::string w;
      if (!c.well_posed)
        w = "closed loop not well-posed";
      else if (!c.stable)
        w = "closed loop unstable (max pole real part " + significant_text(c.max_pole_real, 10) +
            ")";
      else if (!c.below_level)
        w = "closed-loop norm not certified below gamma " + significant_text(best.gamma, 10) +
            ": " + c.level_message;
      else if (!(c.hinf_norm < best.gamma))
        w = "closed-loop norm " + significant_text(c.hinf_norm, 10) + " not below gamma " +
            significant_text(best.gamma, 10) + " (the level test did not see the peak)";
      if (!cert || w.empty() || !cert->stable) {
        why = w;
        K = std::move(Kf);
        cert = std::move(c);
      }
      if (w.empty()) break;
    }
    // A stable closed loop whose norm slightly exceeds the γ of its controller (rounding in the
    // controller next to the optimum) still certifies its own norm as an achievable bound: the
    // norm computed, then proved by the level test just above it.
    // (Skipped when an earlier controller already certified a bound at or below this γ: its own
    // norm bound would not be smaller, up to rounding.)
    // Whether a failure of this controller ends the search (certificate failures exhausted, or
    // no feasible γ above it left to resume from).
    const bool last_try = certificate_failures + 1 > kMaxCertificateFailures || b.displaced.empty();
    if (!why.empty() && cert && cert->well_posed && cert->stable &&
        !(alternative && alternative->gamma <= best.gamma)) {
      // The norm not computed above: now, if this is the last controller the search will try.
      if (std::isnan(cert->hinf_norm_upper) && !alternative && last_try)
        add_closed_loop_norm(*cert, kReportedNormTol);
      const ClosedLoopCertificate& c = *cert;
      const double bound = c.hinf_norm_upper * (1.0 + kOwnNormMargin);
      if (std::isfinite(bound) && (!alternative || bound < alternative->gamma) &&
          certify_closed_loop(P, *K, bound).certified()) {
        HinfResult r;
        r.status = Status::kSolved;
        r.K = *K;
        r.gamma = bound;
        r.X = unscale_x(N, best.X);
        r.Y = unscale_y(N, best.Y);
        r.closed_loop_norm = c.hinf_norm;
        r.closed_loop_max_pole_real = c.max_pole_real;
        r.closed_loop_stable = true;
        r.message = "solved: gamma = " + significant_text(r.gamma, 10) +
                    " (the certified closed-loop norm of the controller designed at gamma = " +
                    significant_text(best.gamma, 10) + ")";
        alternative = std::move(r);
      }
    }
    // The lower end of the answer; named in the message when certificate failures left a gap
    // wider than the tolerance between it and the γ returned.
    auto finish = [&b, &opt](HinfResult r) {
      r.gamma_infeasible = r.degenerate ? 0.0 : b.infeasible;
      if (!r.degenerate && b.infeasible > 0.0 && r.gamma > b.infeasible * (1.0 + opt.tol))
        r.message +=
            "; the Riccati conditions fail at gamma = " + significant_text(b.infeasible, 10) +
            " (controllers in between failed the certificate)";
      return r;
    };
    if (why.empty() && alternative && alternative->gamma < best.gamma) {
      alternative->iterations = search.iterations();
      return finish(*alternative);
    }
    if (why.empty()) {
      const ClosedLoopCertificate& c = *cert;
      HinfResult r;
      r.status = Status::kSolved;
      r.K = std::move(*K);
      r.gamma = best.gamma;
      r.X = unscale_x(N, best.X);
      r.Y = unscale_y(N, best.Y);
      r.closed_loop_norm = c.hinf_norm;
      r.closed_loop_max_pole_real = cert->max_pole_real;
      r.closed_loop_stable = true;
      r.iterations = search.iterations();
      r.message = "solved: gamma = " + significant_text(r.gamma, 10) + ", closed-loop norm " +
                  significant_text(r.closed_loop_norm, 10);
      if (degenerate_candidate) {
        const double scale =
            P.system().D().norm() + P.system().C().norm() + P.system().B().norm() + P.A().norm();
        if (r.closed_loop_norm <= kZeroClosedLoopRelative * scale) {
          r.degenerate = true;
          r.gamma = 0.0;
          r.message = "solved: degenerate optimum gamma = 0 (closed loop numerically zero, norm " +
                      significant_text(r.closed_loop_norm, 10) + ")";
        } else {
          r.message +=
              " (optimum below " + significant_text(best.gamma, 10) + ", not resolved further)";
        }
      }
      return finish(std::move(r));
    }
    if (opt.on_certificate_failure) opt.on_certificate_failure(best.gamma, why);
    ++certificate_failures;
    // A certified bound ends the search when it lies within the tolerance of the γ whose
    // controller just failed: the search would go on only above that γ, where no controller can
    // beat the bound by more than tol (typically a controller within 1e-5 of the optimum whose
    // closed-loop norm reads above γ in the 9th digit; random30u of the benchmark, whose
    // controllers fail the certificate over 3e-4 above the Riccati boundary). Or when this was
    // the last try.
    if (alternative && (last_try || alternative->gamma <= best.gamma * (1.0 + opt.tol))) {
      alternative->iterations = search.iterations();
      return finish(*alternative);
    }
    if (last_try)
      return fail(
          Status::kNumericalFailure,
          "no certified controller: at gamma = " + significant_text(best.gamma, 10) + ", " + why,
          search.iterations());
    // Resume above the failed γ: the next controller is the one a step above it, the step
    // (in log γ) 0.9·tol_log after the first failure and doubling with each further one, so that
    // a band of failing controllers (random30u: 3e-4 wide) costs a few certificates, not one per
    // tol/2. Every γ above a feasible one is feasible, so the test there only supplies X and Y;
    // lo is set just under it so that the bracket counts as closed (lo is no longer an
    // infeasibility bound after a certificate failure: b.infeasible keeps that).
    degenerate_candidate = false;
    const double failed = best.gamma;
    b.lo_kind = GammaFailure::kParrott;  // no indicator: bisect
    width_back[0] = width_back[1] = std::numeric_limits<double>::infinity();
    const double step = 0.9 * tol_log * std::ldexp(1.0, certificate_failures - 1);
    const double target = failed * std::exp(step);
    if (target < b.displaced.back().gamma && search.budget_left()) {
      GammaTest t = search.test(target);
      if (t.feasible()) {
        b.history.push_back(scalars_of(t));
        b.hi = std::move(t);
        b.lo = std::max(failed, target * std::exp(-0.9 * tol_log));
        continue;
      }
    }
    b.lo = failed;
    b.hi = std::move(b.displaced.back());
    b.displaced.pop_back();
  }
}

}  // namespace maglev::synthesis
