#include "synthesis/hinf_synthesis.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <vector>

#include "core/checks.h"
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
// Accuracy of the closed-loop norm reported (norms::hinf_norm's relative tolerance).
constexpr double kReportedNormTol = 1e-9;
// A controller's own norm as a bound: proved by the level test this far above the computed
// upper end (σ̄ evaluations differ by rounding amplified by the closed loop's conditioning).
constexpr double kOwnNormMargin = 1e-7;

std::string number(double x) {
  std::ostringstream os;
  os.precision(10);
  os << x;
  return os.str();
}

// The search state: the largest γ known infeasible (lo), with the condition it failed, and the
// smallest known feasible (hi). The secant step uses the smooth indicator of lo's failing
// condition (hinf_gamma_test.h `indicator`) at both ends, with Illinois weights that keep regula
// falsi superlinear; the feasible tests displaced from hi (ascending from the top of the stack)
// are kept to resume from when a certificate fails.
struct Bracket {
  double lo = 0.0;  // 0: none yet
  GammaFailure lo_kind = GammaFailure::kParrott;
  double lo_f = std::numeric_limits<double>::quiet_NaN();
  std::optional<GammaTest> hi;
  double lo_weight = 1.0, hi_weight = 1.0;
  int lo_kept = 0, hi_kept = 0;  // consecutive steps in which that end did not move
  std::vector<GammaTest> displaced;
  double infeasible = 0.0;  // largest γ that failed (a)–(d), never raised by a certificate failure
};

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
    if (t.feasible()) {
      if (b.hi && t.gamma >= b.hi->gamma) return;
      if (b.hi) b.displaced.push_back(std::move(*b.hi));
      b.hi = std::move(t);
      b.hi_kept = 0;
      b.hi_weight = 1.0;
      // Illinois: an end kept twice in a row has its indicator halved, so that the next secant
      // step lands on its other side.
      if (++b.lo_kept >= 2) b.lo_weight *= 0.5;
    } else if (t.gamma >= b.lo) {
      b.infeasible = std::max(b.infeasible, t.gamma);
      b.lo = t.gamma;
      b.lo_kind = t.failure;
      b.lo_f = indicator(t, t.failure);
      b.lo_kept = 0;
      b.lo_weight = 1.0;
      if (++b.hi_kept >= 2) b.hi_weight *= 0.5;
    }
  }

  // Next γ inside (lo, hi): a secant step in log γ on lo's indicator when both ends carry it
  // with the right signs, else the geometric midpoint; kept at least `margin` inside either end
  // so that the bracket closes once the estimate is accurate. `bisect` forces the midpoint
  // (Brent's safeguard: after a step that did not halve the bracket).
  double next(const Bracket& b, bool bisect) const {
    const double tl = std::log(b.lo), th = std::log(b.hi->gamma);
    const double width = th - tl;
    double tc = 0.5 * (tl + th);
    const double margin = std::min(0.45 * std::log1p(opt_.tol), 0.5 * width);
    const double fl = b.lo_weight * b.lo_f;
    const double fh = b.hi_weight * indicator(*b.hi, b.lo_kind);
    if (!bisect && std::isfinite(fl) && std::isfinite(fh) && fl < 0.0 && fh > 0.0)
      tc = tl + width * (-fl) / (fh - fl);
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
                  "no gamma <= gmax = " + number(opt.gmax) + " is feasible: at gmax, " + t.message,
                  search.iterations());
    GammaSearch::record(b, std::move(t));
  } else {
    const double first = b.lo > 0.0 ? 2.0 * b.lo : 1.0;
    for (double g = first; !b.hi; g *= 10.0) {
      if (g > first * kUpperSearchRatio || !search.budget_left())
        return fail(Status::kInfeasible,
                    "no feasible gamma found up to " + number(g / 10.0) +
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
  bool slow_step = false;
  for (;;) {
    while (!degenerate_candidate && b.lo < b.hi->gamma &&
           std::log(b.hi->gamma) - std::log(b.lo) > tol_log) {
      if (!search.budget_left())
        return fail(Status::kNumericalFailure,
                    "iteration limit reached with gamma in [" + number(b.lo) + ", " +
                        number(b.hi->gamma) + "]",
                    search.iterations());
      const double before = std::log(b.hi->gamma) - std::log(b.lo);
      GammaSearch::record(b, search.test(search.next(b, slow_step)));
      slow_step = std::log(b.hi->gamma) - std::log(b.lo) > 0.5 * before;
    }
    // 5. Controller at hi: the descriptor evaluation first, the explicit one if that fails.
    const GammaTest& best = *b.hi;
    std::string why;
    std::optional<lti::StateSpace> K;
    std::optional<ClosedLoopCertificate> cert;
    for (int form = 0; form < 2 && !(cert && cert->certified()); ++form) {
      std::optional<lti::StateSpace> K0;
      if (form == 0)
        K0 = central_controller(N.plant, best);
      else
        K0 = central_controller_explicit(N.plant, best);
      if (!K0) continue;
      std::optional<lti::StateSpace> Kf = recover_controller(N, *K0);
      if (Kf && P.is_discrete()) Kf = bilinear_to_discrete(*Kf, P.Ts());
      if (!Kf) {
        if (form == 0) why = "controller not realisable (loop shift ill-posed or pole at s = 1)";
        continue;
      }
      // 6. Certificate on the original plant: stable and ‖F_l(P, K)‖∞ < γ by the level test.
      ClosedLoopCertificate c = certify_closed_loop(P, *Kf, best.gamma);
      std::string w;
      if (!c.well_posed)
        w = "closed loop not well-posed";
      else if (!c.stable)
        w = "closed loop unstable (max pole real part " + number(c.max_pole_real) + ")";
      else if (!c.below_level)
        w = "closed-loop norm not certified below gamma " + number(best.gamma) + ": " +
            c.level_message;
      if (form == 0 || w.empty() || !cert || !cert->stable) {
        why = w;
        K = std::move(Kf);
        cert = std::move(c);
      }
    }
    // A stable closed loop whose norm slightly exceeds the γ of its controller (rounding in the
    // controller next to the optimum) still certifies its own norm as an achievable bound: the
    // norm computed, then proved by the level test just above it.
    // (Skipped when an earlier controller already certified a bound at or below this γ: its own
    // norm bound would not be smaller, up to rounding.)
    if (!why.empty() && cert && cert->well_posed && cert->stable &&
        !(alternative && alternative->gamma <= best.gamma)) {
      ClosedLoopCertificate c =
          certify_closed_loop(P, *K, std::numeric_limits<double>::quiet_NaN(), kReportedNormTol);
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
        r.message = "solved: gamma = " + number(r.gamma) +
                    " (the certified closed-loop norm of the controller designed at gamma = " +
                    number(best.gamma) + ")";
        alternative = std::move(r);
      }
    }
    // The lower end of the answer; named in the message when certificate failures left a gap
    // wider than the tolerance between it and the γ returned.
    auto finish = [&b, &opt](HinfResult r) {
      r.gamma_infeasible = r.degenerate ? 0.0 : b.infeasible;
      if (!r.degenerate && b.infeasible > 0.0 && r.gamma > b.infeasible * (1.0 + opt.tol))
        r.message += "; the Riccati conditions fail at gamma = " + number(b.infeasible) +
                     " (controllers in between failed the certificate)";
      return r;
    };
    if (why.empty() && alternative && alternative->gamma < best.gamma) {
      alternative->iterations = search.iterations();
      return finish(*alternative);
    }
    if (why.empty()) {
      // The norm reported, computed once for the controller returned.
      const ClosedLoopCertificate c =
          certify_closed_loop(P, *K, std::numeric_limits<double>::quiet_NaN(), kReportedNormTol);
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
      r.message =
          "solved: gamma = " + number(r.gamma) + ", closed-loop norm " + number(r.closed_loop_norm);
      if (degenerate_candidate) {
        const double scale =
            P.system().D().norm() + P.system().C().norm() + P.system().B().norm() + P.A().norm();
        if (r.closed_loop_norm <= kZeroClosedLoopRelative * scale) {
          r.degenerate = true;
          r.gamma = 0.0;
          r.message = "solved: degenerate optimum gamma = 0 (closed loop numerically zero, norm " +
                      number(r.closed_loop_norm) + ")";
        } else {
          r.message += " (optimum below " + number(best.gamma) + ", not resolved further)";
        }
      }
      return finish(std::move(r));
    }
    if (opt.on_certificate_failure) opt.on_certificate_failure(best.gamma, why);
    if ((++certificate_failures > kMaxCertificateFailures || b.displaced.empty()) && alternative) {
      alternative->iterations = search.iterations();
      return finish(*alternative);
    }
    if (certificate_failures > kMaxCertificateFailures || b.displaced.empty())
      return fail(Status::kNumericalFailure,
                  "no certified controller: at gamma = " + number(best.gamma) + ", " + why,
                  search.iterations());
    // Resume above the failed γ.
    degenerate_candidate = false;
    b.lo = best.gamma;
    b.lo_kind = GammaFailure::kParrott;  // no indicator: bisect
    b.lo_f = std::numeric_limits<double>::quiet_NaN();
    b.hi = std::move(b.displaced.back());
    b.displaced.pop_back();
  }
}

}  // namespace maglev::synthesis
