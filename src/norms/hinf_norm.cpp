#include "norms/hinf_norm.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <utility>
#include <vector>

#include "core/checks.h"
#include "core/number_text.h"
#include "lti/analysis.h"
#include "mateq/francis_qr.h"
#include "norms/detail/frequency_evaluator.h"
#include "norms/detail/lapack_eigen.h"
#include "norms/level_set.h"

namespace maglev::norms {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = std::numbers::pi;

// A pole closer to the axis (circle) than this multiple of ε·‖A‖ is taken to be on it: the
// backward error of a balanced QR iteration is a small multiple of ε‖A‖ (Golub & Van Loan,
// §7.5.6), so such a pole cannot be told from one on the axis.
constexpr double kPoleOnAxisFactor = 100.0;

// Eigenvalues of H(γ) (pencil) on the axis (circle): norms/level_set.h's on-axis test.
// Before the iteration stops, σ̄ is also read next to every eigenvalue μ = a + jω of H(γ) near
// the axis whose distance from it is not negligible (|a| between kLevelAxisRelTol·|μ|, or the
// absolute tolerance, and kNearAxisRel·|μ|; on ν = μ² and for discrete log z likewise; see
// also kNearAxisSplit): at ω, ω ± |a| and ω ± 2|a|, where the crossing that μ stands for lies
// if rounding moved it off the axis.
// On an ill-conditioned level set (a 40-state closed loop at γ ≈ 3.4e5, random20u of the
// synthesis benchmark: ‖H²‖ ≈ 8e14) the two crossings of a peak at 1.053 rad/s, 2.7e-5 above
// γ, came out as μ ≈ ±0.055 + 1.116j, accepted as one crossing whose midpoints miss the peak;
// a σ̄ above γ at such a point restarts the iteration from it (Bruinsma & Steinbuch's
// candidates from the imaginary parts).
constexpr double kNearAxisRel = 0.1;
// ... and only those no farther from the axis than a double eigenvalue split by rounding can
// move them: |Im ν| ≤ kNearAxisSplit·√(tol·|ν|) with tol the absolute axis tolerance above (the
// square root of a perturbation splits a double eigenvalue, as two crossings merging at a peak;
// random20u's pair: 0.3·√(tol·|ν|)), so that the lightly damped modes of a well-conditioned
// system (|Im ν| ≈ 2ζ|ν|) are not read five times each.
constexpr double kNearAxisSplit = 10.0;

// Without a crossing interval, the polish searches ±1 % around the peak (at least ±1e-3 rad/s
// near ω = 0): the initial candidate was already within tol of the norm, so the maximum is near.
constexpr double kPolishHalfWidth = 1e-2;
constexpr double kPolishMinWidth = 1e-1;
// Brent's minimisation without derivatives (R. P. Brent, "Algorithms for Minimization without
// Derivatives", Prentice-Hall 1973, ch. 5: parabolic interpolation safeguarded by golden-section
// steps) on −σ̄. Near a smooth maximum σ̄ ≈ σ* − ½κ(ω − ω*)², so the parabolic steps converge
// superlinearly, where golden-section steps shrink the bracket by 0.618 an evaluation. The
// search stops when the bracket is narrower than 4·kPolishXTol·|ω| (plus kPolishXTolAbs of the
// initial width): for a resonance of damping ζ (κ ≈ σ*/(ζω)²) σ̄ is then within a relative
// ½(4·kPolishXTol/ζ)² of its peak, 8e-14 at ζ = 1e-3.
constexpr double kPolishXTol = 1e-10;
constexpr double kPolishXTolAbs = 1e-12;
// A cap on the evaluations for a rough σ̄ (golden-section steps only: 0.618⁴⁰ ≈ 4e-9 of the
// bracket).
constexpr int kPolishMaxEvaluations = 40;
// σ̄ is evaluated with a relative error of a few ε·cond; improvements below 64 ε are noise.
constexpr double kPolishGain = 64.0 * kEps;

// Maximises σ̄ on [lo, hi] from the known point (x0, f0) inside it; returns (ω, σ̄) of the best
// point seen, which is the local maximum for a unimodal σ̄ and a valid lower bound otherwise.
std::pair<double, double> brent_max(detail::FrequencyEvaluator& eval, double lo, double hi,
                                    double x0, double f0) {
  const double cgold = 0.5 * (3.0 - std::sqrt(5.0));
  const double abs_tol = kPolishXTolAbs * (hi - lo);
  double a = lo, b = hi;
  double x = std::clamp(x0, lo, hi), w = x, v = x;
  double fx = -f0, fw = fx, fv = fx;  // minimising −σ̄
  double d = 0.0, e = 0.0;
  for (int k = 0; k < kPolishMaxEvaluations; ++k) {
    const double xm = 0.5 * (a + b);
    const double tol1 = kPolishXTol * std::abs(x) + abs_tol, tol2 = 2.0 * tol1;
    if (std::abs(x - xm) <= tol2 - 0.5 * (b - a)) break;
    bool golden = true;
    if (std::abs(e) > tol1) {
      // The parabola through (x, fx), (w, fw), (v, fv): its vertex x + p/q.
      const double r = (x - w) * (fx - fv);
      double q = (x - v) * (fx - fw);
      double p = (x - v) * q - (x - w) * r;
      q = 2.0 * (q - r);
      if (q > 0.0) p = -p;
      q = std::abs(q);
      const double e_prev = e;
      e = d;
      if (std::abs(p) < std::abs(0.5 * q * e_prev) && p > q * (a - x) && p < q * (b - x)) {
        d = p / q;
        const double u = x + d;
        if (u - a < tol2 || b - u < tol2) d = xm >= x ? tol1 : -tol1;
        golden = false;
      }
    }
    if (golden) {
      e = x >= xm ? a - x : b - x;
      d = cgold * e;
    }
    const double u = std::abs(d) >= tol1 ? x + d : x + (d >= 0.0 ? tol1 : -tol1);
    const double fu = -eval.sigma_max(u);
    if (fu <= fx) {
      (u >= x ? a : b) = x;
      v = w, fv = fw;
      w = x, fw = fx;
      x = u, fx = fu;
    } else {
      (u < x ? a : b) = u;
      if (fu <= fw || w == x) {
        v = w, fv = fw;
        w = u, fw = fu;
      } else if (fu <= fv || v == x || v == w) {
        v = u, fv = fu;
      }
    }
  }
  return {x, -fx};
}

double matrix_norm1(const Matrix& M) {
  return M.size() == 0 ? 0.0 : M.cwiseAbs().colwise().sum().maxCoeff();
}

// Buffers of one hinf_norm call, kept per thread between calls: a 60-state norm touches about
// 8n² doubles, and glibc gives such blocks back to the kernel at free and page-faults them in
// again in the next call (measured: a third of a 60-state norm). SLICOT's AB13DD gets the same
// from its caller's DWORK.
struct Workspace {
  lti::BalancedStates bal;
  detail::FrequencyEvaluator eval;
  HamiltonianLevelSet level_set;
  detail::GeneralizedEigenvalues gen_eig;
  Matrix Lm, Mm, hess_scratch;
  std::vector<double> hess_work;
  std::vector<double> axis, near;
};

}  // namespace

double sigma_max_refined_at(const lti::StateSpace& sys, double omega) {
  demand(!std::isnan(omega), "sigma_max_refined_at", "the frequency is NaN");
  if (sys.nu() == 0 || sys.ny() == 0) return 0.0;
  if (!sys.is_discrete() && std::isinf(omega)) return detail::sigma_max(sys.D().cast<Complex>());
  const Complex z = sys.is_discrete() ? std::polar(1.0, omega * sys.Ts()) : Complex(0.0, omega);
  return detail::sigma_max_refined(sys.A(), sys.B(), sys.C(), sys.D().cast<Complex>(), z);
}

double sigma_max_at(const lti::StateSpace& sys, double omega) {
  demand(!std::isnan(omega), "sigma_max_at", "the frequency is NaN");
  const auto n = sys.nx();
  if (sys.nu() == 0 || sys.ny() == 0) return 0.0;
  if (!sys.is_discrete() && std::isinf(omega)) return detail::sigma_max(sys.D().cast<Complex>());
  const Complex z = sys.is_discrete() ? std::polar(1.0, omega * sys.Ts()) : Complex(0.0, omega);
  if (n == 0) return detail::sigma_max(sys.D().cast<Complex>());
  ComplexMatrix M = -sys.A().cast<Complex>();
  M.diagonal().array() += z;
  Eigen::PartialPivLU<ComplexMatrix> lu(M);
  const double rcond = lu.rcond();
  if (!(rcond > kEps)) return kInf;
  const ComplexMatrix G =
      sys.D().cast<Complex>() + sys.C().cast<Complex>() * lu.solve(sys.B().cast<Complex>());
  return detail::sigma_max(G);
}

SigmaMaxReader::SigmaMaxReader(const lti::StateSpace& sys) : Ts_(sys.Ts()) {
  if (sys.nu() == 0 || sys.ny() == 0) return;
  static_gain_ = detail::sigma_max(sys.D().cast<Complex>());
  if (sys.nx() > 0)
    eval_ = std::make_unique<detail::FrequencyEvaluator>(sys.A(), sys.B(), sys.C(), sys.D(),
                                                         sys.is_discrete());
}

SigmaMaxReader::~SigmaMaxReader() = default;

double SigmaMaxReader::plain(double omega) { return read(omega, false); }
double SigmaMaxReader::refined(double omega) { return read(omega, true); }

double SigmaMaxReader::read(double omega, bool refined) {
  demand(!std::isnan(omega), "SigmaMaxReader", "the frequency is NaN");
  if (!eval_) return static_gain_;
  const double w = Ts_ > 0.0 ? omega * Ts_ : omega;
  return refined ? eval_->sigma_max_refined(w) : eval_->sigma_max(w);
}

namespace {

std::vector<double> read_all(const lti::StateSpace& sys, const std::vector<double>& omegas,
                             bool refined) {
  SigmaMaxReader reader(sys);
  std::vector<double> s;
  s.reserve(omegas.size());
  for (const double w : omegas) s.push_back(refined ? reader.refined(w) : reader.plain(w));
  return s;
}

}  // namespace

std::vector<double> sigma_max_at(const lti::StateSpace& sys, const std::vector<double>& omegas) {
  return read_all(sys, omegas, false);
}

std::vector<double> sigma_max_refined_at(const lti::StateSpace& sys,
                                         const std::vector<double>& omegas) {
  return read_all(sys, omegas, true);
}

namespace {

// eps·‖A‖/min|λ| above which every σ̄ is evaluated accurately from the start (the DC motor's
// closed loop: about eps·3e6/2e-7 ≈ 3e-3): there the fast evaluation is off in the 4th digit, and
// the check at the end would only send the pass round again.
constexpr double kRefineAlways = 1e-4;

// A norm without the level-set iteration: no inputs or no outputs, or no dynamics reaching the
// output (G ≡ D whatever the poles, as AB13DD does for B = 0, C = 0); nullopt otherwise.
std::optional<HinfNormResult> trivial_norm(const lti::StateSpace& sys, double sigma_d) {
  HinfNormResult r;
  r.status = Status::kSolved;
  r.frequency = 0.0;
  if (sys.nu() == 0 || sys.ny() == 0) {
    r.message = "empty system: no inputs or no outputs";
    r.norm = r.upper_bound = 0.0;
    return r;
  }
  if (sys.nx() == 0 || sys.B().isZero(0.0) || sys.C().isZero(0.0)) {
    r.message = "static gain";
    r.norm = r.upper_bound = sigma_d;
    return r;
  }
  return std::nullopt;
}

// The Bruinsma–Steinbuch candidate set of the initial lower bound: ω = 0, one frequency per pole
// (or only `seed`, when given) and, discrete, ω = π/Ts; in the evaluator's frequency (θ = ωTs
// when discrete), ascending, without repeats. For a pole pair of natural frequency ω_n and
// damping ζ the candidate is the resonance ω_n·√(1 − 2ζ²) of the standard second-order mode (ω_n
// for ζ ≥ 1/√2 and for real poles); a discrete pole is taken through s = log(z)/Ts.
std::vector<double> candidate_frequencies(const ComplexVector& poles, bool discrete, double Ts,
                                          const double* seed) {
  std::vector<double> cand{0.0};
  if (seed != nullptr && std::isfinite(*seed)) cand.push_back(discrete ? *seed * Ts : *seed);
  for (Eigen::Index i = 0; i < poles.size() && seed == nullptr; ++i) {
    Complex s = poles(i);
    if (s.imag() < 0.0) continue;  // its conjugate gives the same frequency
    if (discrete) {
      if (std::abs(s) == 0.0) continue;
      s = std::log(s);
    }
    const double wn = std::abs(s);
    if (wn == 0.0) continue;
    const double zeta = -s.real() / wn;
    double w = (s.imag() > 0.0 && std::abs(zeta) < std::sqrt(0.5))
                   ? wn * std::sqrt(1.0 - 2.0 * zeta * zeta)
                   : wn;
    if (discrete) w = std::min(w, kPi);
    cand.push_back(w);
  }
  if (discrete) cand.push_back(kPi);
  std::sort(cand.begin(), cand.end());
  cand.erase(std::unique(cand.begin(), cand.end()), cand.end());
  return cand;
}

// One pass of the level-set iteration on a system with dynamics (trivial_norm found none of its
// cases), in the thread's workspace: balance, poles, the initial lower bound γ_lb, the iteration
// on the eigenvalues of H((1 + tol)γ_lb), the polish of the peak, the check of its reading.
class LevelSetPass {
 public:
  LevelSetPass(const lti::StateSpace& sys, const HinfNormOptions& options, double sigma_d,
               Workspace& ws)
      : sys_(sys),
        options_(options),
        discrete_(sys.is_discrete()),
        Ts_(sys.Ts()),
        n_(sys.nx()),
        sigma_d_(sigma_d),
        ws_(ws),
        eval_(ws.eval) {}

  HinfNormResult run(bool refined, bool* disagrees, const double* seed) {
    if (!balance_and_find_poles(refined)) return r_;
    const bool check_zero = choose_evaluation(refined);
    if (pole_on_axis()) return r_;
    if (!initial_lower_bound(seed)) return r_;
    iterate();
    if (has_solution(r_.status) && std::isfinite(w_peak_)) polish();
    r_.norm = gamma_lb_;
    // The polish reads σ̄ at other frequencies: a value above the proved level is rounding.
    r_.upper_bound = std::max(upper_, r_.norm);
    r_.frequency = discrete_ ? w_peak_ / Ts_ : w_peak_;
    if (!r_.stable) r_.message += " (unstable: the peak gain on the axis, not an H∞ norm)";
    if (disagrees != nullptr && !eval_.refined() && has_solution(r_.status) &&
        std::isfinite(gamma_lb_) && gamma_lb_ > 0.0)
      *disagrees = peak_reading_disagrees(check_zero);
    return r_;
  }

 private:
  // Balances the state coordinates (does not change G), reduces A to Hessenberg form once and
  // takes the poles from it; false (r_ says why) when their QR iteration fails.
  bool balance_and_find_poles(bool refined) {
    lti::balance_states(sys_.A(), sys_.B(), sys_.C(), ws_.bal);
    eval_.reset(ws_.bal.A, ws_.bal.B, ws_.bal.C, sys_.D(), discrete_);
    eval_.set_refined(refined);
    // The poles from a real Schur form, which the fast σ̄ readings then use (O(n²·m) back
    // substitutions); from mateq::kFrancisMaxOrder (where that iteration stops being the faster,
    // mateq/francis_qr.h), or if it fails, from LAPACK with the Hessenberg readings.
    if (n_ >= mateq::kFrancisMaxOrder || !eval_.use_schur_form(poles_))
      poles_ = detail::hessenberg_eigenvalues(eval_.hessenberg(), ws_.hess_scratch, ws_.hess_work);
    if (poles_.size() != n_) {
      r_.status = Status::kNumericalFailure;
      r_.message = "the QR iteration for the poles did not converge";
      return false;
    }
    a_norm_ = std::max(matrix_norm1(ws_.bal.A), std::numeric_limits<double>::min());
    return true;
  }

  // Whether the peak's reading is checked at ω = 0 too (peak_reading_disagrees); switches the
  // evaluator to the accurate readings where the fast ones cannot be trusted.
  bool choose_evaluation(bool refined) {
    if (refined || discrete_) return true;
    // The Hessenberg form carries rounding of order eps·‖A‖, which moves a pole λ by up to that
    // much: relative eps·‖A‖/|λ|. Where that is large (kRefineAlways; the DC motor's −2e-7 …
    // −3e6) σ̄ near such a pole is off beyond any tolerance, so every σ̄ is evaluated the
    // accurate way. Continuous time only: the discrete norm keeps the fast evaluation.
    double smallest = kInf;
    for (Eigen::Index i = 0; i < n_; ++i) smallest = std::min(smallest, std::abs(poles_(i)));
    if (kEps * a_norm_ > kRefineAlways * smallest) eval_.set_refined(true);
    // Short of that, the peak found and ω = 0 (where slow poles weigh most) are checked the
    // accurate way at the end (disagrees; O(n²) evaluations), and the pass repeated accurately
    // if they differ. The peak always: eps·‖A‖/min|λ| does not see a non-normal A (the closed
    // loop of chain60's controller 5e-5 above its optimum, eps·‖A‖/min|λ| = 0.02·tol, read σ̄
    // 13.34 where it is 12.91). The check at ω = 0 only where slow poles can matter
    // (eps·‖A‖/min|λ| > tol/10; the Skogestad mixed-sensitivity loop: 2e4·tol).
    return kEps * a_norm_ > 0.1 * options_.tol * smallest;
  }

  // Sets r_.stable; true (r_ complete: an infinite peak gain) when a pole is on the axis (circle)
  // to the accuracy of the QR iteration (kPoleOnAxisFactor).
  bool pole_on_axis() {
    const double pole_tol = kPoleOnAxisFactor * kEps * a_norm_;
    r_.stable = true;
    for (Eigen::Index i = 0; i < n_; ++i) {
      const Complex lam = poles_(i);
      const double margin = discrete_ ? 1.0 - std::abs(lam) : -lam.real();
      if (!(margin > 0.0)) r_.stable = false;
      if (std::abs(margin) <=
          (discrete_ ? kPoleOnAxisFactor * kEps * std::max(1.0, a_norm_) : pole_tol)) {
        r_.status = Status::kSolved;
        r_.stable = false;
        r_.norm = kInf;
        const double theta = std::abs(std::arg(lam));
        r_.frequency = discrete_ ? theta / Ts_ : std::abs(lam.imag());
        r_.message = std::string("a pole on the ") +
                     (discrete_ ? "unit circle" : "imaginary axis") + ": the peak gain is infinite";
        return true;
      }
    }
    return false;
  }

  // Raises (γ_lb, ω_peak) to σ̄ at ω when higher.
  void raise_lower_bound(double w) {
    const double g = eval_.sigma_max(w);
    if (g > gamma_lb_) {
      gamma_lb_ = g;
      w_peak_ = w;
    }
  }

  // γ_lb and its frequency from the candidate set (and σ̄(D) at ω = ∞); false (r_ complete) when
  // that already decides the norm: unbounded, or G zero at every test frequency.
  bool initial_lower_bound(const double* seed) {
    gamma_lb_ = -1.0;
    w_peak_ = 0.0;
    for (double w : candidate_frequencies(poles_, discrete_, Ts_, seed)) raise_lower_bound(w);
    if (!discrete_ && sigma_d_ > gamma_lb_) {
      gamma_lb_ = sigma_d_;
      w_peak_ = kInf;
    }
    if (!std::isfinite(gamma_lb_)) {
      // A candidate hit a pole within the evaluator's singularity test though no pole is on the
      // axis by the test above: report what was found.
      r_.status = Status::kSolved;
      r_.stable = false;
      r_.norm = kInf;
      r_.frequency = discrete_ ? w_peak_ / Ts_ : w_peak_;
      r_.message = "σ̄ is unbounded at a pole next to the axis";
      return false;
    }
    if (gamma_lb_ > 0.0) return true;
    // G vanishes at every candidate: try a few more frequencies spread over the poles' range
    // before calling G identically zero.
    const double wmax = discrete_ ? kPi : std::max(1.0, poles_.cwiseAbs().maxCoeff());
    for (int k = 1; k <= 16 && gamma_lb_ <= 0.0; ++k)
      raise_lower_bound(std::min(wmax * std::pow(10.0, -8.0 + 0.5 * k), discrete_ ? kPi : kInf));
    if (gamma_lb_ > 0.0) return true;
    r_.status = Status::kSolved;
    r_.message = "G is zero at every test frequency: the norm is 0";
    r_.norm = 0.0;
    r_.frequency = 0.0;
    return false;
  }

  // The level-set iteration: raise γ_lb until H((1 + tol)γ_lb) has no crossing interval above
  // the level, nor a near-axis frequency whose σ̄ exceeds it.
  void iterate() {
    ws_.level_set.reset(ws_.bal.A, ws_.bal.B, ws_.bal.C, sys_.D());
    if (discrete_) {
      ws_.Lm.setZero(2 * n_, 2 * n_);
      ws_.Mm.setZero(2 * n_, 2 * n_);
    }
    ws_.axis.clear();
    ws_.axis.reserve(static_cast<std::size_t>(2 * n_));
    ws_.near.clear();
    ws_.near.reserve(static_cast<std::size_t>(2 * n_));
    bracket_lo_ = bracket_hi_ = w_peak_;
    r_.status = Status::kSolvedInaccurately;
    r_.message = "no convergence within max_iterations";
    for (int it = 0; it < options_.max_iterations; ++it) {
      const double gamma = (1.0 + options_.tol) * gamma_lb_;
      const bool ok = crossings(gamma);
      r_.iterations = it + 1;
      if (!ok) {
        r_.status = Status::kNumericalFailure;
        r_.message = "the QR/QZ iteration for the level-set eigenvalues did not converge";
        return;
      }
      if (!ws_.axis.empty() && raise_by_midpoints(gamma)) continue;
      // No interval above γ (none, or the axis eigenvalues were spurious or a tangency): the
      // norm lies in [γ_lb, γ], unless a near-axis frequency says otherwise.
      if (restart_from_near(gamma)) continue;
      r_.status = Status::kSolved;
      r_.message = "converged";
      upper_ = gamma;
      return;
    }
  }

  // The crossings of level γ: the frequencies of the eigenvalues of H(γ) (continuous) or of the
  // symplectic pencil (discrete) on the axis (circle), into ws_.axis, and those near it into
  // ws_.near; false when the eigenvalue iteration fails.
  bool crossings(double gamma) {
    ws_.level_set.build(gamma);  // the blocks of H(γ), or of the pencil below
    ws_.axis.clear();
    ws_.near.clear();
    return discrete_ ? pencil_crossings() : hamiltonian_crossings();
  }

  // Van Loan's method: jω is an eigenvalue of H(γ) iff ν = −ω² is one of H1 (a real negative ν
  // stays real under the real QR iteration, see hamiltonian_eigenvalues.h).
  bool hamiltonian_crossings() {
    HamiltonianLevelSet& level_set = ws_.level_set;
    if (!level_set.compute_squared_eigenvalues()) return false;
    const double abs_tol = level_set.nu_abs_tol();
    for (Eigen::Index i = 0; i < n_; ++i) {
      const Complex nu = level_set.nu(i);
      if (nu.imag() < 0.0) continue;  // its conjugate gives the same frequency
      const bool on_axis = level_set.nu_on_axis(nu);
      if (on_axis) ws_.axis.push_back(std::sqrt(std::max(0.0, -nu.real())));
      if (nu.real() < 0.0 && std::abs(nu.imag()) <= 2.0 * kNearAxisRel * std::abs(nu) &&
          std::abs(nu.imag()) <= kNearAxisSplit * std::sqrt(abs_tol * std::abs(nu)) &&
          (!on_axis || std::abs(nu.imag()) > 2.0 * kLevelAxisRelTol * std::abs(nu))) {
        const Complex mu = std::sqrt(nu);
        add_near(std::abs(mu.imag()), std::abs(mu.real()), kInf);
      }
    }
    return true;
  }

  // The symplectic pencil L − zM of the discrete level set; its eigenvalues through s = log z.
  bool pencil_crossings() {
    const HamiltonianLevelSet& level_set = ws_.level_set;
    const Matrix &F = level_set.F(), &G12 = level_set.G12(), &G21 = level_set.G21();
    Matrix &Lm = ws_.Lm, &Mm = ws_.Mm;
    Lm.topLeftCorner(n_, n_) = F;
    Lm.topRightCorner(n_, n_) = G12;
    Lm.bottomRightCorner(n_, n_).setIdentity();
    Mm.topLeftCorner(n_, n_).setIdentity();
    Mm.bottomLeftCorner(n_, n_) = -G21;
    Mm.bottomRightCorner(n_, n_) = F.transpose();
    const double scale = std::max({1.0, matrix_norm1(Lm), matrix_norm1(Mm)});
    if (!ws_.gen_eig.compute(Lm, Mm)) return false;
    const double abs_tol = kLevelAxisAbsFactor * kEps * scale;
    for (Eigen::Index i = 0; i < 2 * n_; ++i) {
      const Complex z = ws_.gen_eig.eigenvalue(i);
      if (!std::isfinite(z.real()) || !std::isfinite(z.imag()) || std::abs(z) == 0.0) continue;
      if (z.imag() < 0.0) continue;
      const Complex s = std::log(z);  // Re s = log|z|, Im s = θ ∈ [0, π]
      const bool on_axis = on_imaginary_axis(s, abs_tol);
      if (on_axis) ws_.axis.push_back(s.imag());
      if (std::abs(s.real()) <= kNearAxisRel * std::abs(s) &&
          std::abs(s.real()) <= kNearAxisSplit * std::sqrt(abs_tol * std::abs(s)) &&
          (!on_axis || std::abs(s.real()) > kLevelAxisRelTol * std::abs(s))) {
        add_near(s.imag(), std::abs(s.real()), kPi);
      }
    }
    return true;
  }

  // μ = a + jω off the axis by rounding: the crossing it stands for lies within a few |a| of ω
  // (kNearAxisRel); frequencies kept in [0, top].
  void add_near(double w, double a, double top) {
    for (const double k : {-2.0, -1.0, 0.0, 1.0, 2.0})
      if (w + k * a >= 0.0 && w + k * a <= top) ws_.near.push_back(w + k * a);
  }

  // σ̄ at the midpoint of every crossing interval (at the one crossing if single); the best raises
  // γ_lb, with its interval kept as the polish bracket. True when it lies above γ: the iteration
  // goes on from it.
  bool raise_by_midpoints(double gamma) {
    std::vector<double>& axis = ws_.axis;
    std::sort(axis.begin(), axis.end());
    double best = -1.0, w_best = 0.0, lo_best = 0.0, hi_best = 0.0;
    auto try_frequency = [&](double w, double lo, double hi) {
      const double g = eval_.sigma_max(w);
      if (g > best) {
        best = g;
        w_best = w;
        lo_best = lo;
        hi_best = hi;
      }
    };
    if (axis.size() == 1) try_frequency(axis.front(), axis.front(), axis.front());
    for (std::size_t k = 0; k + 1 < axis.size(); ++k)
      try_frequency(0.5 * (axis[k] + axis[k + 1]), axis[k], axis[k + 1]);
    if (best > gamma_lb_) {
      gamma_lb_ = best;
      w_peak_ = w_best;
      bracket_lo_ = lo_best;
      bracket_hi_ = hi_best;
    }
    return best > gamma;
  }

  // The near-axis frequencies (kNearAxisRel): a σ̄ above γ at one of them restarts the iteration
  // from it (true).
  bool restart_from_near(double gamma) {
    double g_near = gamma, w_near = 0.0;
    for (const double w : ws_.near) {
      double g = eval_.sigma_max(w);
      // Next to a lightly damped pole the Hessenberg reading can be high in the 5th digit
      // (chain16's closed loop of the synthesis benchmark: 2e-5): a value above γ counts only
      // as its refined reading.
      if (g > g_near && !eval_.refined()) g = eval_.sigma_max_refined(w);
      if (g > g_near) g_near = g, w_near = w;
    }
    if (!(g_near > gamma)) return false;
    gamma_lb_ = g_near;
    w_peak_ = bracket_lo_ = bracket_hi_ = w_near;
    return true;
  }

  // Polish: the stopping test only brackets the norm in [γ_lb, (1 + tol) γ_lb]; Brent's
  // search for the local maximum of σ̄ next to the peak found usually closes the gap to rounding
  // level at the price of a few O(n²) evaluations. It can only raise γ_lb (every value is a σ̄ at
  // some frequency), so the bound above still holds.
  void polish() {
    const bool crossing_bracket = bracket_hi_ > bracket_lo_;
    if (!crossing_bracket) {
      const double half = kPolishHalfWidth * std::max(std::abs(w_peak_), kPolishMinWidth);
      bracket_lo_ = w_peak_ - half;
      bracket_hi_ = w_peak_ + half;
    }
    bracket_lo_ = std::max(bracket_lo_, 0.0);
    if (discrete_) bracket_hi_ = std::min(bracket_hi_, kPi);
    // A peak at ω = 0 without a crossing interval: σ̄ is even in ω (G(−jω) = conj G(jω)), so
    // ω = 0 is stationary and σ̄(ω) ≈ σ̄(0) + ½σ̄''(0)ω² next to it; one evaluation inside the
    // polish interval tells a maximum at 0 (nothing to polish) from a peak beside it.
    const bool flat_at_zero = w_peak_ == 0.0 && bracket_lo_ == 0.0 && !crossing_bracket &&
                              eval_.sigma_max(0.5 * bracket_hi_) <= gamma_lb_ * (1.0 + kPolishGain);
    if (flat_at_zero) return;
    const auto [w_max, g_max] = brent_max(eval_, bracket_lo_, bracket_hi_, w_peak_, gamma_lb_);
    // Gains within rounding of γ_lb are not an improvement (a flat peak at ω = 0 stays at 0).
    if (g_max > gamma_lb_ * (1.0 + kPolishGain)) {
      gamma_lb_ = g_max;
      w_peak_ = w_max;
    }
  }

  // The lower bound γ_lb is a σ̄ the fast evaluator computed: checked once the accurate way (and
  // σ̄ at ω = 0 against it when `check_zero`); true when they differ by more than tol/2.
  bool peak_reading_disagrees(bool check_zero) {
    const double check = eval_.sigma_max_refined(w_peak_);
    if (!(std::abs(check - gamma_lb_) <= 0.5 * options_.tol * gamma_lb_)) return true;
    if (w_peak_ == 0.0 || !check_zero) return false;
    const double at_zero = eval_.sigma_max_refined(0.0);
    return !(at_zero <= gamma_lb_ * (1.0 + 0.5 * options_.tol));
  }

  const lti::StateSpace& sys_;
  const HinfNormOptions& options_;
  const bool discrete_;
  const double Ts_;
  const Eigen::Index n_;
  const double sigma_d_;
  Workspace& ws_;
  detail::FrequencyEvaluator& eval_;
  ComplexVector poles_;
  double a_norm_ = 0.0;
  // The lower bound and where σ̄ reaches it; the crossing interval [lo, hi] whose midpoint last
  // raised γ_lb: σ̄ exceeded the level there, so it holds a local maximum, polished at the end.
  double gamma_lb_ = -1.0, w_peak_ = 0.0;
  double bracket_lo_ = 0.0, bracket_hi_ = 0.0;
  // The level whose level set ended the iteration (no crossing interval above it): ‖G‖ ≤ upper_.
  double upper_ = kInf;
  HinfNormResult r_;
};

// One pass of the level-set iteration; `refined`: every σ̄ by the accurate evaluation.
// `disagrees` (when not null) is set when the fast evaluation at the peak found differs from the
// accurate one by more than tol/2: the caller then repeats the pass refined, with `seed` the
// peak frequency of the first pass: the initial lower bound is then σ̄ there and at ω = 0
// instead of at one frequency per pole (any σ̄ is a valid lower bound; the level-set iteration
// converges from it as from the pole candidates, and n/2 accurate readings are saved).
HinfNormResult hinf_norm_pass(const lti::StateSpace& sys, const HinfNormOptions& options,
                              bool refined, bool* disagrees, const double* seed = nullptr) {
  constexpr std::string_view where = "hinf_norm";
  demand(options.tol > 0.0 && options.tol <= 0.1, where,
         "tol must lie in (0, 0.1], got " + fixed_text(options.tol, 6));
  demand(options.max_iterations >= 1, where, "max_iterations must be >= 1");
  const double sigma_d = detail::sigma_max(sys.D().cast<Complex>());
  if (std::optional<HinfNormResult> r = trivial_norm(sys, sigma_d)) return std::move(*r);
  thread_local Workspace ws;
  return LevelSetPass(sys, options, sigma_d, ws).run(refined, disagrees, seed);
}

}  // namespace

HinfNormResult hinf_norm(const lti::StateSpace& sys, const HinfNormOptions& options) {
  bool disagrees = false;
  HinfNormResult r = hinf_norm_pass(sys, options, false, &disagrees);
  if (!disagrees) return r;
  // The Hessenberg evaluation was off by more than the tolerance at the peak (poles that are
  // small against ‖A‖, or a non-normal A): the whole iteration again with the accurate one.
  const double seed = r.frequency;
  r = hinf_norm_pass(sys, options, true, nullptr, &seed);
  if (has_solution(r.status)) r.message += " (gains re-evaluated with iterative refinement)";
  return r;
}

}  // namespace maglev::norms
