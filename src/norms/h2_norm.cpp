#include "norms/h2_norm.h"

#include <cmath>
#include <limits>

#include "lti/analysis.h"
#include "mateq/lyapunov.h"
#include "norms/detail/lapack_eigen.h"

namespace maglev::norms {

H2NormResult h2_norm(const lti::StateSpace& sys) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  H2NormResult r;
  const bool discrete = sys.is_discrete();
  const auto n = sys.nx();
  const double d_energy = sys.D().squaredNorm();  // trace(D Dᵀ)
  if (n == 0 || sys.B().isZero(0.0) || sys.C().isZero(0.0)) {
    r.stable = true;
    if (n > 0) {
      const ComplexVector ev =
          detail::hessenberg_eigenvalues(Eigen::HessenbergDecomposition<Matrix>(sys.A()).matrixH());
      for (Eigen::Index i = 0; i < ev.size(); ++i)
        if (discrete ? !(std::abs(ev(i)) < 1.0) : !(ev(i).real() < 0.0)) r.stable = false;
    }
    r.status = Status::kSolved;
    if (!discrete && d_energy > 0.0) {
      r.norm = kInf;
      r.message = "D ≠ 0: the H2 norm of a continuous system with a direct feedthrough is infinite";
    } else {
      r.norm = discrete ? std::sqrt(d_energy) : 0.0;
      r.message = "no dynamics reach the output: G ≡ D";
    }
    return r;
  }

  const lti::BalancedStates bal = lti::balance_states(sys.A(), sys.B(), sys.C());
  const Eigen::HessenbergDecomposition<Matrix> hd(bal.A);
  const ComplexVector poles = detail::hessenberg_eigenvalues(hd.matrixH());
  if (poles.size() != n) {
    r.message = "the QR iteration for the poles did not converge";
    return r;
  }
  for (Eigen::Index i = 0; i < n; ++i)
    if (discrete ? !(std::abs(poles(i)) < 1.0) : !(poles(i).real() < 0.0)) r.stable = false;
  if (!r.stable) {
    r.status = Status::kAssumptionViolated;
    r.norm = kInf;
    r.message = std::string("unstable: a pole ") +
                (discrete ? "on or outside the unit circle" : "in the closed right half plane") +
                ", the H2 norm is infinite";
    return r;
  }
  if (!discrete && d_energy > 0.0) {
    r.status = Status::kSolved;
    r.norm = kInf;
    r.message = "D ≠ 0: the H2 norm of a continuous system with a direct feedthrough is infinite";
    return r;
  }

  const Matrix BBt = bal.B * bal.B.transpose();
  const mateq::LyapunovResult ly = discrete ? mateq::solve_discrete_lyapunov(bal.A, BBt)
                                            : mateq::solve_continuous_lyapunov(bal.A, BBt);
  r.relative_residual = ly.relative_residual;
  if (!has_solution(ly.status)) {
    r.status = ly.status == Status::kAssumptionViolated ? Status::kNumericalFailure : ly.status;
    r.message = "the controllability Gramian could not be computed: " + ly.message;
    r.norm = kInf;
    return r;
  }
  // trace(C P Cᵀ) is ≥ 0 in exact arithmetic; rounding in a nearly uncontrollable direction can
  // make it a tiny negative number, which is zero to working accuracy.
  const double energy = (bal.C * ly.X * bal.C.transpose()).trace() + (discrete ? d_energy : 0.0);
  r.norm = std::sqrt(std::max(0.0, energy));
  r.status = ly.status;
  r.message = ly.status == Status::kSolved ? "solved" : "Gramian inaccurate: " + ly.message;
  return r;
}

}  // namespace maglev::norms
