#include "lti/discretize.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>

#include "core/checks.h"
#include "core/number_text.h"
#include "lti/analysis.h"
#include "lti/signal_csv.h"

namespace maglev::lti {

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
// ‖A·Ts‖₁ (balanced) at which ε·‖A·Ts‖₁ reaches 1e-8, the relative accuracy c2d is tested to.
constexpr double kMaxNormTimesTs = 1e-8 / kEps;

// 2^round(log2(x)) for x > 0: scalings by powers of 2 are exact.
double power_of_two_near(double x) {
  return std::ldexp(1.0, static_cast<int>(std::lround(std::log2(x))));
}

}  // namespace

DiscretizationMethod discretization_method_from_string(std::string_view name) {
  if (name == "zoh") return DiscretizationMethod::kZoh;
  if (name == "foh") return DiscretizationMethod::kFoh;
  if (name == "tustin") return DiscretizationMethod::kTustin;
  throw InvalidInput("unknown discretization method \"" + std::string(name) +
                     "\" (zoh, foh or tustin)");
}

std::string_view to_string(DiscretizationMethod method) {
  switch (method) {
    case DiscretizationMethod::kZoh:
      return "zoh";
    case DiscretizationMethod::kFoh:
      return "foh";
    case DiscretizationMethod::kTustin:
      return "tustin";
  }
  return "unknown";
}

HoldMatrices hold_matrices(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B,
                           double Ts, bool first_order) {
  constexpr std::string_view where = "hold_matrices";
  demand(std::isfinite(Ts) && Ts > 0.0, where, "Ts must be a finite number > 0");
  const Eigen::Index n = A.rows(), m = B.cols();
  // Balanced coordinates x = diag(t) x̃ shrink ‖A‖ and so the number of squarings of the
  // exponential (its backward error is relative to the norm of the whole block matrix).
  const BalancedSystem bal = balance(StateSpace(A, B, Matrix::Zero(0, n), Matrix::Zero(0, m)));
  const Vector& t = bal.scaling;
  const Matrix AT = bal.sys.A() * Ts;
  // Scaling and squaring takes log2(‖A·Ts‖) squarings, and each doubles the rounding error of
  // the integral Γ: its relative error grows like ε·‖A·Ts‖ (lti's test C2d.AccuracyLimit shows
  // it; at Ts = 1e20 the Γ of 1/(s + 1) comes out as 0). Beyond kMaxNormTimesTs the result would
  // not keep the accuracy c2d is tested to, so such a Ts is refused rather than answered wrongly.
  const double norm_ts = AT.lpNorm<1>();
  demand(norm_ts <= kMaxNormTimesTs, where,
         "Ts too large for this system: ||A||_1*Ts = " + significant_text(norm_ts, 3) +
             " exceeds " + significant_text(kMaxNormTimesTs, 3) +
             ", beyond which the matrix exponential loses more than 1e-8 of relative accuracy "
             "(its error grows like eps*||A||*Ts); at such a Ts the sampled system is its DC "
             "gain");
  // Each input column scaled (exactly, by a power of 2) to the size of A·Ts, so that a huge or
  // tiny B neither dominates the norm nor is lost against A; Γ is linear in B.
  const double a_size = std::max(AT.lpNorm<1>(), 1.0);
  Vector s = Vector::Ones(m);
  for (Eigen::Index j = 0; j < m; ++j) {
    const double bj = (bal.sys.B().col(j) * Ts).lpNorm<1>();
    if (bj > 0.0 && std::isfinite(bj)) s(j) = power_of_two_near(a_size / bj);
  }
  const Matrix BT = bal.sys.B() * Ts * s.asDiagonal();
  const Eigen::Index size = first_order ? n + 2 * m : n + m;
  Matrix M = Matrix::Zero(size, size);
  M.topLeftCorner(n, n) = AT;
  M.block(0, n, n, m) = BT;
  if (first_order) M.block(n, n + m, m, m).setIdentity();
  const Matrix E = M.exp();
  demand(E.allFinite(), where, "the matrix exponential overflows (|A|*Ts too large)");
  const Vector si = s.cwiseInverse(), ti = t.cwiseInverse();
  HoldMatrices h;
  h.Phi = t.asDiagonal() * E.topLeftCorner(n, n) * ti.asDiagonal();
  h.Gamma1 = t.asDiagonal() * E.block(0, n, n, m) * si.asDiagonal();
  if (first_order) h.Gamma2 = t.asDiagonal() * E.block(0, n + m, n, m) * si.asDiagonal();
  return h;
}

StateSpace c2d(const StateSpace& sys, double Ts, DiscretizationMethod method,
               double prewarp_rad_s) {
  constexpr std::string_view where = "c2d";
  demand(!sys.is_discrete(), where, "the system is already discrete");
  demand(std::isfinite(Ts) && Ts > 0.0, where, "Ts must be a finite number > 0");
  demand(std::isfinite(prewarp_rad_s) && prewarp_rad_s >= 0.0, where,
         "prewarp frequency must be a finite number >= 0");
  demand(prewarp_rad_s == 0.0 || method == DiscretizationMethod::kTustin, where,
         "a prewarp frequency applies to the tustin method only");
  const Eigen::Index n = sys.nx();
  switch (method) {
    case DiscretizationMethod::kZoh: {
      if (n == 0) return StateSpace::gain(sys.D(), Ts);
      HoldMatrices h = hold_matrices(sys.A(), sys.B(), Ts, false);
      return StateSpace(std::move(h.Phi), std::move(h.Gamma1), sys.C(), sys.D(), Ts);
    }
    case DiscretizationMethod::kFoh: {
      if (n == 0) return StateSpace::gain(sys.D(), Ts);
      const HoldMatrices h = hold_matrices(sys.A(), sys.B(), Ts, true);
      // ξ[k] = x[k] − Γ2 u[k] removes u[k+1] from the update x[k+1] = Φx + (Γ1 − Γ2)u[k] + Γ2
      // u[k+1]
      Matrix Bd = h.Gamma1 + (h.Phi - Matrix::Identity(n, n)) * h.Gamma2;
      Matrix Dd = sys.D() + sys.C() * h.Gamma2;
      return StateSpace(h.Phi, std::move(Bd), sys.C(), std::move(Dd), Ts);
    }
    case DiscretizationMethod::kTustin: {
      double h = Ts / 2.0;
      if (prewarp_rad_s > 0.0) {
        demand(prewarp_rad_s < std::numbers::pi / Ts, where,
               "prewarp frequency must be below the Nyquist frequency pi/Ts");
        // s = (ω / tan(ωTs/2)) (z − 1)/(z + 1) matches G at s = jω exactly
        h = std::tan(prewarp_rad_s * Ts / 2.0) / prewarp_rad_s;
      }
      if (n == 0) return StateSpace::gain(sys.D(), Ts);
      const Matrix I = Matrix::Identity(n, n);
      const Eigen::PartialPivLU<Matrix> lu(I - h * sys.A());
      demand(lu.rcond() > static_cast<double>(n) * kEps, where,
             "tustin: I - A*h is singular to working precision (rcond " +
                 shortest_text(lu.rcond()) + "; a pole at or near s = 1/h = " +
                 shortest_text(1.0 / h) + ", h = Ts/2 or tan(w*Ts/2)/w)");
      Matrix Ad = lu.solve(I + h * sys.A());
      const Matrix MB = lu.solve(sys.B());
      Matrix Bd = 2.0 * h * MB;
      // C M = (M^T C^T)^T: a solve with the transposed factors, (I - hA)^T = U^T L^T P
      const Eigen::PartialPivLU<Matrix> lut((I - h * sys.A()).transpose());
      Matrix Cd = lut.solve(sys.C().transpose()).transpose();
      Matrix Dd = sys.D() + h * sys.C() * MB;
      return StateSpace(std::move(Ad), std::move(Bd), std::move(Cd), std::move(Dd), Ts);
    }
  }
  throw InvalidInput("c2d: unknown method");
}

}  // namespace maglev::lti
