#include "synthesis/hinf_synthesis.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <sstream>
#include <vector>

#include "core/checks.h"
#include "core/number_text.h"
#include "synthesis/bilinear.h"
#include "synthesis/closed_loop_certificate.h"
#include "synthesis/hinf_gamma_feasibility.h"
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
  std::string infeasible_by;  // what shows it infeasible (HinfResult::gamma_infeasible_by)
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
  GammaSearch(const GeneralizedPlant& Pn, const HinfOptions& o)
      : Pn_(Pn), opt_(o), parrott_(parrott_bound(Pn)) {}

  /// parrott_bound of the normalised plant, computed once for every test.
  double parrott() const { return parrott_; }

  GammaTest test(double gamma) {
    ++iterations_;
    GammaTest t = test_gamma(Pn_, gamma, parrott_);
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
      if (t.gamma >= b.infeasible) {
        b.infeasible = t.gamma;
        b.infeasible_by = std::string(to_string(t.failure));
      }
      b.lo = t.gamma;
      b.lo_kind = t.failure;
    }
  }

  // Next γ inside (lo, hi): a secant step on the indicator of lo's failing condition
  // (hinf_gamma_feasibility.h `indicator`; in the variable where it is nearly linear,
  // variable_of, so the step converges superlinearly from either side), the geometric midpoint
  // when that root falls outside the bracket or `bisect` is set (Brent's safeguard: after three
  // steps that together did not halve the bracket). Kept at least `margin` inside either end:
  // once the estimate is accurate the next test lands just across the root and the bracket
  // closes.
  //
  // While lo is an infeasibility bound of another kind (an X or Y condition, or the Parrott
  // bound), the coupling condition's root, extrapolated from the feasible tests, is a second
  // estimate, and the larger of the two is taken: γ_opt is the largest of the conditions'
  // boundaries, and X growing without bound (X ⪰ 0 failing through infinity) drives ρ(XY) past γ²
  // before X itself fails, so on most plants the X/Y boundary lies below the optimum (chain4:
  // 0.4676 against 0.7328) and converging on it first costs tests that only raise lo. In γ² that
  // extrapolation from far above lands a little below the optimum (ρ grows as γ falls), so the
  // next test brackets the coupling root; in log γ the indicator is convex there and the
  // secant's root stays above the optimum, one-sided. The definiteness indicators of X and Y
  // (1/λ_max, falling to zero as X or Y grows without bound at its boundary) are extrapolated
  // from the feasible tests the same way, in log γ: while lo is the Parrott bound, which has no
  // indicator, the search would otherwise bisect towards it (mixsyn9 of the benchmark: five
  // bisections from γ = 1 to 0.511, its optimum 0.518 just above the Parrott bound 0.5).
  double next(const Bracket& b, bool bisect) const {
    const double tl = std::log(b.lo), th = std::log(b.hi->gamma);
    const double width = th - tl;
    double tc = 0.5 * (tl + th);
    const double margin = std::min(0.45 * std::log1p(opt_.tol), 0.5 * width);
    if (!bisect) {
      std::optional<double> r = secant_root(b, b.lo_kind, tl, th);
      if (b.lo_kind != GammaFailure::kCoupling && b.lo <= b.infeasible) {
        for (const GammaFailure kind :
             {GammaFailure::kCoupling, GammaFailure::kXIndefinite, GammaFailure::kYIndefinite}) {
          if (kind == b.lo_kind) continue;
          const std::optional<double> rc = secant_root(b, kind, tl, th);
          if (rc && (!r || *rc > *r)) r = rc;
        }
      }
      if (r) tc = *r;
    }
    return std::exp(std::clamp(tc, tl + margin, th - margin));
  }

 private:
  enum class Variable { kLogGamma, kGammaSquared };

  // The coupling indicator γ²/ρ(XY) − 1 is nearly linear in γ² both far above the optimum (ρ
  // varies slowly there) and next to it (where ρ grows like 1/(γ − γ_b) over a relative range
  // of a few per cent), the others (signed axis distance², 1/λ of X or Y) in log γ.
  static Variable variable_of(GammaFailure kind) {
    return kind == GammaFailure::kCoupling ? Variable::kGammaSquared : Variable::kLogGamma;
  }

  // The root in (tl, th) (t = log γ) of the secant on `kind`'s indicator as a function of
  // variable_of(kind), through p1, the end of the bracket with the smaller finite |indicator|
  // (the best estimate so far), and p2, the test nearest to it in t with a finite indicator
  // (Dekker's previous iterate when the search converges from one side, the other end when it
  // alternates); nullopt when there is no such pair or the root lies outside.
  static std::optional<double> secant_root(const Bracket& b, GammaFailure kind, double tl,
                                           double th) {
    const GammaTest *p1 = nullptr, *p2 = nullptr;
    double a1 = std::numeric_limits<double>::infinity();
    for (const GammaTest& h : b.history) {
      const double a = std::abs(indicator(h, kind));
      if ((h.gamma == b.lo || h.gamma == b.hi->gamma) && a < a1) p1 = &h, a1 = a;
    }
    double d2 = std::numeric_limits<double>::infinity();
    for (const GammaTest& h : b.history) {
      if (!p1 || h.gamma == p1->gamma || !std::isfinite(indicator(h, kind))) continue;
      const double d = std::abs(std::log(h.gamma / p1->gamma));
      if (d < d2) p2 = &h, d2 = d;
    }
    if (!p2) return std::nullopt;
    const bool squared = variable_of(kind) == Variable::kGammaSquared;
    auto x_of = [squared](double g) { return squared ? g * g : std::log(g); };
    const double x1 = x_of(p1->gamma), x2 = x_of(p2->gamma);
    const double f1 = indicator(*p1, kind), f2 = indicator(*p2, kind);
    if (f1 == f2) return std::nullopt;
    const double x = x1 - f1 * (x1 - x2) / (f1 - f2);
    if (squared && !(x > 0.0)) return std::nullopt;
    const double r = squared ? 0.5 * std::log(x) : x;
    if (!(r > tl && r < th)) return std::nullopt;
    return r;
  }

  const GeneralizedPlant& Pn_;
  const HinfOptions& opt_;
  const double parrott_;  // parrott_bound(Pn_), for every test
  int iterations_ = 0;
};

HinfResult fail(Status s, std::string msg, int iterations = 0) {
  HinfResult r;
  r.status = s;
  r.message = std::move(msg);
  r.iterations = iterations;
  return r;
}

// A solved result: controller K certified at `gamma`, designed at the γ of `at` (whose Riccati
// solutions are returned), with the closed-loop figures of its certificate `c`.
HinfResult solved(const NormalizedPlant& N, const GammaTest& at, lti::StateSpace K, double gamma,
                  const ClosedLoopCertificate& c, std::string message) {
  HinfResult r;
  r.status = Status::kSolved;
  r.K = std::move(K);
  r.gamma = gamma;
  r.X = unscale_x(N, at.X);
  r.Y = unscale_y(N, at.Y);
  r.closed_loop_norm = c.hinf_norm;
  r.closed_loop_max_pole_real = c.max_pole_real;
  r.closed_loop_stable = true;
  r.message = std::move(message);
  return r;
}

// Step 1: the continuous plant the synthesis works on (P itself, or its bilinear image); nullopt
// when the bilinear map is undefined (a pole at z = -1).
std::optional<GeneralizedPlant> bilinear_image(const GeneralizedPlant& P) {
  auto c = bilinear_to_continuous(P.system());
  if (!c) return std::nullopt;
  return GeneralizedPlant(std::move(*c), P.ny(), P.nu());
}

// Step 5: the central controller at a feasible γ by both evaluations (descriptor and explicit),
// transformed back to P's inputs, outputs and time domain; nullopt where one is not realisable.
std::array<std::optional<lti::StateSpace>, 2> controllers_at(const GeneralizedPlant& P,
                                                             const NormalizedPlant& N,
                                                             const GammaTest& at) {
  std::array<std::optional<lti::StateSpace>, 2> K;
  for (int form = 0; form < 2; ++form) {
    const std::optional<lti::StateSpace> K0 =
        form == 0 ? std::optional<lti::StateSpace>(central_controller(N.plant, at))
                  : central_controller_explicit(N.plant, at);
    if (!K0) continue;
    K[form] = recover_controller(N, *K0);
    if (K[form] && P.is_discrete()) K[form] = bilinear_to_discrete(*K[form], P.Ts());
  }
  return K;
}

// Why certificate `c` of a controller designed at γ fails; empty when it holds.
std::string certificate_failure(const ClosedLoopCertificate& c, double gamma) {
  if (!c.well_posed) return "closed loop not well-posed";
  if (!c.stable)
    return "closed loop unstable (max pole real part " + significant_text(c.max_pole_real, 10) +
           ")";
  if (!c.below_level)
    return "closed-loop norm not certified below gamma " + significant_text(gamma, 10) + ": " +
           c.level_message;
  if (!(c.hinf_norm < gamma))
    return "closed-loop norm " + significant_text(c.hinf_norm, 10) + " not below gamma " +
           significant_text(gamma, 10) + " (the level test did not see the peak)";
  return {};
}

// HinfResult::gamma_certified_by: which controller, and the certificate that holds for it at
// `gamma` (c: its figures; the level test is repeated at `gamma` when that differs from c.level).
std::string certified_by(const ClosedLoopCertificate& c, double gamma, const std::string& which) {
  return which + ": closed loop F_l(P, K) on the original plant stable (max pole real part " +
         significant_text(c.max_pole_real, 6) + "), ||F_l(P, K)||_inf < " +
         significant_text(gamma, 10) + " proved by the level test, closed-loop norm " +
         significant_text(c.hinf_norm, 10) + " by hinf_norm";
}

// The controller of one γ and its certificate: the first candidate that certifies, else the one
// whose failure is reported (a stable closed loop in preference to an unstable one).
struct CertifiedController {
  std::optional<lti::StateSpace> K;
  std::optional<ClosedLoopCertificate> cert;
  std::string why;  // empty: certified
};

// Step 6: certificate on the original plant, the candidate with the smaller ‖A_K‖ first, the
// other if that fails. Next to the optimum one of them can carry a pole near infinity that the
// other does not (chain60 of the benchmark: ‖A‖ of the closed loop 3.5e9 against 1.7e5), whose
// stiff closed loop is both the worse controller and the costlier certificate (refined readings
// by dense LU). A certificate is: stable, ‖F_l(P, K)‖∞ < γ by the level test, and the norm
// (computed for the result) below γ as well: two computations of the peak that fail differently
// on an ill-conditioned closed loop. The norm also when the level test failed by a σ̄ within tol
// of γ (the controller's own norm may then end the search as a bound), if this candidate's
// certificate is the one kept; not when σ̄ was found farther above (random30u: five such
// failures, each norm on a stiff closed loop as dear as the level test), nor for a second
// candidate failing the level test after a stable first one (whose certificate is kept:
// random60u's descriptor controller).
CertifiedController certify_controllers(const GeneralizedPlant& P,
                                        std::array<std::optional<lti::StateSpace>, 2> candidates,
                                        double gamma, double tol) {
  CertifiedController best;
  if (!candidates[0] && !candidates[1])
    best.why = "controller not realisable (loop shift ill-posed or pole at s = 1)";
  auto size = [](const std::optional<lti::StateSpace>& k) {
    return k ? k->A().norm() : std::numeric_limits<double>::infinity();
  };
  const int first = size(candidates[1]) < size(candidates[0]) ? 1 : 0;
  for (int form : {first, 1 - first}) {
    if (!candidates[form]) continue;
    ClosedLoopCertificate c = certify_closed_loop(P, *candidates[form], gamma);
    const bool kept_if_failed = !best.cert || !best.cert->stable;
    if (c.stable &&
        (c.below_level || (kept_if_failed && !(c.level_sigma_found > gamma * (1.0 + tol)))))
      add_closed_loop_norm(c, kReportedNormTol);
    std::string why = certificate_failure(c, gamma);
    const bool certified = why.empty();
    if (!best.cert || certified || !best.cert->stable) {
      best.why = std::move(why);
      best.K = std::move(candidates[form]);
      best.cert = std::move(c);
    }
    if (certified) break;
  }
  return best;
}

// Step 4 and the loop of steps 4–6: the γ-iteration on the normalised plant, each feasible upper
// end's controller certified; a γ whose controller fails the certificate becomes the new lower
// end and the search resumes above it.
class GammaIteration {
 public:
  GammaIteration(const GeneralizedPlant& P, const NormalizedPlant& N, const HinfOptions& opt)
      : P_(P), N_(N), opt_(opt), search_(N.plant, opt) {}

  HinfResult run() {
    const double parrott = search_.parrott();
    if (std::optional<HinfResult> r = find_upper_end(parrott)) return std::move(*r);
    if (std::optional<HinfResult> r = find_lower_end(parrott)) return std::move(*r);
    for (;;) {
      if (std::optional<HinfResult> r = close_bracket()) return std::move(*r);
      const GammaTest& best = *b_.hi;
      // A bound certified by an earlier controller's own norm below this γ is the answer
      // whatever this controller's certificate shows (certified: the bound is smaller; failed:
      // the bound lies within tol of it), so the certificate is not computed.
      if (alternative_at_or_below(std::nextafter(best.gamma, 0.0))) return finish(*alternative_);
      CertifiedController c =
          certify_controllers(P_, controllers_at(P_, N_, best), best.gamma, opt_.tol);
      // Whether a failure of this controller ends the search (certificate failures exhausted, or
      // no feasible γ above it left to resume from).
      const bool last_try =
          certificate_failures_ + 1 > kMaxCertificateFailures || b_.displaced.empty();
      if (!c.why.empty()) offer_own_norm_bound(best, c, last_try);
      if (c.why.empty()) {
        if (alternative_ && alternative_->gamma < best.gamma) return finish(*alternative_);
        return finish(solved_at(best, std::move(c)));
      }
      if (opt_.on_certificate_failure) opt_.on_certificate_failure(best.gamma, c.why);
      ++certificate_failures_;
      // A certified bound ends the search when it lies within the tolerance of the γ whose
      // controller just failed: the search would go on only above that γ, where no controller
      // can beat the bound by more than tol (typically a controller within 1e-5 of the optimum
      // whose closed-loop norm reads above γ in the 9th digit; random30u of the benchmark, whose
      // controllers fail the certificate over 3e-4 above the Riccati boundary). Or when this was
      // the last try.
      if (alternative_at_or_below(last_try ? std::numeric_limits<double>::infinity()
                                           : best.gamma * (1.0 + opt_.tol)))
        return finish(*alternative_);
      if (last_try)
        return fail(Status::kNumericalFailure,
                    "no certified controller: at gamma = " + significant_text(best.gamma, 10) +
                        ", " + c.why,
                    search_.iterations());
      resume_above(best.gamma);
    }
  }

 private:
  // Step 4a: the upper end, gmax (infeasible there: no answer) or decades upward from twice the
  // lower end until feasible. Returns the outcome when the search ends here.
  std::optional<HinfResult> find_upper_end(double parrott) {
    b_.lo = std::max(opt_.gmin, parrott);
    if (std::isfinite(opt_.gmax)) {
      GammaTest t = search_.test(opt_.gmax);
      if (!t.feasible())
        return fail(Status::kInfeasible,
                    "no gamma <= gmax = " + significant_text(opt_.gmax, 10) +
                        " is feasible: at gmax, " + t.message,
                    search_.iterations());
      GammaSearch::record(b_, std::move(t));
      return std::nullopt;
    }
    const double first = b_.lo > 0.0 ? 2.0 * b_.lo : 1.0;
    for (double g = first; !b_.hi; g *= 10.0) {
      if (g > first * kUpperSearchRatio || !search_.budget_left())
        return fail(Status::kInfeasible,
                    "no feasible gamma found up to " + significant_text(g / 10.0, 10) +
                        " although the assumptions hold (numerically unresolved problem)",
                    search_.iterations());
      GammaSearch::record(b_, search_.test(g));
    }
    return std::nullopt;
  }

  // Step 4b: the lower end, max(gmin, Parrott bound), infeasible by (a) at the Parrott bound,
  // tested when gmin lies above it (gmin itself feasible: the answer is gmin). Without a lower
  // bound (0): decades downward until infeasible, or to the degenerate floor, where the optimum
  // is a candidate for γ = 0.
  std::optional<HinfResult> find_lower_end(double parrott) {
    b_.infeasible = b_.lo;  // the Parrott bound (or gmin) is a lower bound
    b_.infeasible_by =
        opt_.gmin > parrott ? "gmin" : std::string(to_string(GammaFailure::kParrott));
    if (opt_.gmin > parrott) {  // gmin above the Parrott bound: it may itself be feasible
      GammaTest t = search_.test(b_.lo);
      const bool feasible = t.feasible();
      GammaSearch::record(b_, std::move(t));
      if (feasible) b_.lo = b_.hi->gamma;  // the answer is gmin itself
    }
    if (b_.lo != 0.0) return std::nullopt;
    const double floor = b_.hi->gamma * kDegenerateFloorRatio;
    while (b_.lo == 0.0) {
      if (!search_.budget_left())
        return fail(Status::kNumericalFailure, "iteration limit reached", search_.iterations());
      const double g = b_.hi->gamma / 10.0;
      if (g < floor) {
        degenerate_candidate_ = true;
        break;
      }
      GammaSearch::record(b_, search_.test(g));
    }
    return std::nullopt;
  }

  // Step 4c: the bracket closed to half the tolerance, leaving the other half for a controller
  // whose certified closed-loop norm, rather than the γ it was computed at, is the bound
  // returned. Brent's safeguard: a bisection when three steps together did not halve the bracket
  // (never two in a row on that account: a bisection halves it up to rounding).
  std::optional<HinfResult> close_bracket() {
    while (!degenerate_candidate_ && b_.lo < b_.hi->gamma &&
           std::log(b_.hi->gamma) - std::log(b_.lo) > tol_log_) {
      if (!search_.budget_left())
        return fail(Status::kNumericalFailure,
                    "iteration limit reached with gamma in [" + significant_text(b_.lo, 10) + ", " +
                        significant_text(b_.hi->gamma, 10) + "]",
                    search_.iterations());
      const double before = std::log(b_.hi->gamma) - std::log(b_.lo);
      GammaSearch::record(b_, search_.test(search_.next(b_, bisect_)));
      bisect_ = !bisect_ && std::log(b_.hi->gamma) - std::log(b_.lo) > 0.5 * width_back_[1];
      width_back_[1] = width_back_[0];
      width_back_[0] = before;
    }
    return std::nullopt;
  }

  // A stable closed loop whose norm slightly exceeds the γ of its controller (rounding in the
  // controller next to the optimum) still certifies its own norm as an achievable bound: the
  // norm computed, then proved by the level test just above it (alternative_at_or_below); a
  // candidate for the alternative answer when below the one kept so far. (Skipped when an
  // earlier controller already certified a bound at or below this γ: its own norm bound would not
  // be smaller, up to rounding.)
  void offer_own_norm_bound(const GammaTest& best, CertifiedController& failed, bool last_try) {
    if (!failed.cert || !failed.cert->well_posed || !failed.cert->stable ||
        (alternative_ && alternative_->gamma <= best.gamma))
      return;
    ClosedLoopCertificate& c = *failed.cert;
    // The norm not computed by the certificate: now, if this is the last controller the search
    // will try and no bound is certified.
    if (std::isnan(c.hinf_norm_upper) && last_try &&
        !alternative_at_or_below(std::numeric_limits<double>::infinity()))
      add_closed_loop_norm(c, kReportedNormTol);
    const double bound = c.hinf_norm_upper * (1.0 + kOwnNormMargin);
    if (!std::isfinite(bound) || (alternative_ && bound >= alternative_->gamma)) return;
    own_norm_bounds_.push_back({bound, best, std::move(*failed.K), std::move(c)});
  }

  // Whether a controller's own norm bound at or below x is certified: the candidates
  // (offer_own_norm_bound) up to x are proved by the level test at their bound in increasing
  // order, those that fail dropped, until one holds; it becomes the alternative answer. Proving
  // only the bounds a decision of the search needs, in that order, gives the alternative that
  // proving each as it is offered would (the smallest certified bound), without the level tests
  // of bounds that a smaller one displaces later (random30u: three bounds offered, one needed).
  bool alternative_at_or_below(double x) {
    for (;;) {
      const auto k = std::min_element(
          own_norm_bounds_.begin(), own_norm_bounds_.end(),
          [](const OwnNormBound& a, const OwnNormBound& b) { return a.bound < b.bound; });
      if (k == own_norm_bounds_.end() || k->bound > x ||
          (alternative_ && k->bound >= alternative_->gamma))
        break;
      OwnNormBound o = std::move(*k);
      own_norm_bounds_.erase(k);
      if (!certify_at_level(P_, o.cert, o.bound).certified()) continue;
      const double designed = o.at.gamma;
      alternative_ = solved(N_, o.at, std::move(o.K), o.bound, o.cert,
                            "solved: gamma = " + significant_text(o.bound, 10) +
                                " (the certified closed-loop norm of the controller designed at "
                                "gamma = " +
                                significant_text(designed, 10) + ")");
      alternative_->gamma_certified_by = certified_by(
          o.cert, o.bound,
          "the central controller designed at gamma = " + significant_text(designed, 10) +
              ", at its own closed-loop norm × (1 + " + significant_text(kOwnNormMargin, 3) + ")");
    }
    return alternative_ && alternative_->gamma <= x;
  }

  // The result of a certified controller at its design γ; at the degenerate floor, γ = 0 when
  // its closed loop is zero to working accuracy.
  HinfResult solved_at(const GammaTest& best, CertifiedController c) {
    const ClosedLoopCertificate& cert = *c.cert;
    HinfResult r = solved(N_, best, std::move(*c.K), best.gamma, cert,
                          "solved: gamma = " + significant_text(best.gamma, 10) +
                              ", closed-loop norm " + significant_text(cert.hinf_norm, 10));
    r.gamma_certified_by = certified_by(cert, best.gamma, "the central controller at gamma");
    if (!degenerate_candidate_) return r;
    const lti::StateSpace& S = P_.system();
    const double scale = S.D().norm() + S.C().norm() + S.B().norm() + P_.A().norm();
    if (r.closed_loop_norm <= kZeroClosedLoopRelative * scale) {
      r.degenerate = true;
      r.gamma = 0.0;
      r.message = "solved: degenerate optimum gamma = 0 (closed loop numerically zero, norm " +
                  significant_text(r.closed_loop_norm, 10) + ")";
    } else {
      r.message +=
          " (optimum below " + significant_text(best.gamma, 10) + ", not resolved further)";
    }
    return r;
  }

  // A solved result with the search's count and the lower end of the answer, named in the
  // message when certificate failures left a gap wider than the tolerance between it and the γ
  // returned.
  HinfResult finish(HinfResult r) const {
    r.iterations = search_.iterations();
    r.gamma_infeasible = r.degenerate ? 0.0 : b_.infeasible;
    r.gamma_infeasible_by = r.degenerate ? "the degenerate optimum (gamma = 0)" : b_.infeasible_by;
    if (!r.degenerate && b_.infeasible > 0.0 && r.gamma > b_.infeasible * (1.0 + opt_.tol))
      r.message +=
          "; the Riccati conditions fail at gamma = " + significant_text(b_.infeasible, 10) +
          " (controllers in between failed the certificate)";
    return r;
  }

  // Resume above the failed γ: the next controller is the one a step above it, the step (in
  // log γ) 0.9·tol_log after the first failure and doubling with each further one, so that a
  // band of failing controllers (random30u: 3e-4 wide) costs a few certificates, not one per
  // tol/2. Every γ above a feasible one is feasible, so the test there only supplies X and Y; lo
  // is set just under it so that the bracket counts as closed (lo is no longer an infeasibility
  // bound after a certificate failure: b_.infeasible keeps that).
  void resume_above(double failed) {
    degenerate_candidate_ = false;
    b_.lo_kind = GammaFailure::kParrott;  // no indicator: bisect
    width_back_[0] = width_back_[1] = std::numeric_limits<double>::infinity();
    const double step = 0.9 * tol_log_ * std::ldexp(1.0, certificate_failures_ - 1);
    const double target = failed * std::exp(step);
    if (target < b_.displaced.back().gamma && search_.budget_left()) {
      GammaTest t = search_.test(target);
      if (t.feasible()) {
        b_.history.push_back(scalars_of(t));
        b_.hi = std::move(t);
        b_.lo = std::max(failed, target * std::exp(-0.9 * tol_log_));
        return;
      }
    }
    b_.lo = failed;
    b_.hi = std::move(b_.displaced.back());
    b_.displaced.pop_back();
  }

  const GeneralizedPlant& P_;
  const NormalizedPlant& N_;
  const HinfOptions& opt_;
  GammaSearch search_;
  // The bracket is closed to log(1 + tol/2) in log γ (close_bracket).
  const double tol_log_ = std::log1p(0.5 * opt_.tol);
  Bracket b_;
  bool degenerate_candidate_ = false;
  int certificate_failures_ = 0;
  std::optional<HinfResult> alternative_;  // best bound certified by a controller's own norm
  // A failed controller's own norm bound, not yet proved (alternative_at_or_below).
  struct OwnNormBound {
    double bound;
    GammaTest at;  // the γ test the controller was designed at
    lti::StateSpace K;
    ClosedLoopCertificate cert;
  };
  std::vector<OwnNormBound> own_norm_bounds_;
  bool bisect_ = false;
  double width_back_[2] = {std::numeric_limits<double>::infinity(),
                           std::numeric_limits<double>::infinity()};
};

void check_options(const HinfOptions& opt) {
  constexpr std::string_view where = "hinf_synthesis";
  demand(opt.tol > 0.0 && opt.tol < 1.0, where, "tol must be in (0, 1)");
  demand(std::isfinite(opt.gmin) && opt.gmin >= 0.0, where, "gmin must be finite and >= 0");
  demand(!(opt.gmax <= opt.gmin) && !std::isnan(opt.gmax), where, "gmax must exceed gmin");
  demand(opt.max_iterations >= 1, where, "max_iterations must be >= 1");
}

}  // namespace

HinfResult hinf_synthesis(const GeneralizedPlant& P, const HinfOptions& opt) {
  check_options(opt);

  // 1. Discrete plants through the bilinear map.
  std::optional<GeneralizedPlant> continuous;
  if (P.is_discrete()) {
    continuous = bilinear_image(P);
    if (!continuous)
      return fail(Status::kNumericalFailure,
                  "the plant has a pole at z = -1, where the bilinear map is undefined");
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

  // 4–6. γ-iteration, controllers and their certificates.
  return GammaIteration(P, N, opt).run();
}

}  // namespace maglev::synthesis
