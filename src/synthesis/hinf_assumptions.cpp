#include "synthesis/hinf_assumptions.h"

#include "core/number_text.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace maglev::synthesis {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
// A mode counts as unstable or marginal when Re λ ≥ −kMarginalRelative·‖A‖: a few hundred
// roundings of the eigenvalue computation. Deliberately tight: the DC-motor case in
// ../shared/cases has genuine stable modes at −2e-7 that a looser margin would misjudge.
constexpr double kMarginalRelative = 1e2 * kEps;
// A PBH matrix is rank deficient when σ_min ≤ kRankRelative·(its norm): an uncontrollable mode
// gives σ_min of order ε·cond; 1e-10 leaves room for eigenvalue conditioning yet is far below any
// mode a Riccati solver in double precision could still steer.
constexpr double kRankRelative = 1e-10;
// Eigenvalues of Â this close to the axis (relative to ‖Â‖) are candidates for an axis zero: a
// double zero on the axis is computed √ε off it.
const double kAxisCandidateRelative = 10.0 * std::sqrt(kEps);

double smallest_singular_value(const ComplexMatrix& M) {
  if (M.rows() == 0 || M.cols() == 0) return std::numeric_limits<double>::infinity();
  Eigen::BDCSVD<ComplexMatrix> svd(M);
  const auto& s = svd.singularValues();
  // M is n×(n+m) or (n+p)×n: its rank-defining singular value is the min(rows, cols)-th.
  return s(s.size() - 1);
}

std::string complex_string(Complex z) {
  return significant_text(z.real(), 6) + (z.imag() < 0 ? " - " : " + ") +
         significant_text(std::abs(z.imag()), 6) + "j";
}

}  // namespace

std::string_view to_string(HinfAssumption a) {
  switch (a) {
    case HinfAssumption::kNone:
      return "none";
    case HinfAssumption::kD12Rank:
      return "rank of D12";
    case HinfAssumption::kD21Rank:
      return "rank of D21";
    case HinfAssumption::kStabilizable:
      return "stabilisability of (A, B2)";
    case HinfAssumption::kDetectable:
      return "detectability of (C2, A)";
    case HinfAssumption::kP12ImaginaryZero:
      return "zero of P12 on the imaginary axis";
    case HinfAssumption::kP21ImaginaryZero:
      return "zero of P21 on the imaginary axis";
  }
  return "unknown";
}

Eigen::Index numerical_rank(const Eigen::Ref<const Matrix>& M) {
  if (M.size() == 0) return 0;
  Eigen::BDCSVD<Matrix> svd(M);
  const auto& s = svd.singularValues();
  if (s(0) == 0.0) return 0;
  const double tol = static_cast<double>(std::max(M.rows(), M.cols())) * kEps * s(0);
  return static_cast<Eigen::Index>((s.array() > tol).count());
}

bool is_stabilizable(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B,
                     Complex* mode) {
  const auto n = A.rows();
  if (n == 0) return true;
  const double normA = std::max(A.norm(), std::numeric_limits<double>::min());
  // The PBH rank is invariant under scaling the input; scaling B to ‖A‖ makes the relative rank
  // test invariant too (a badly scaled actuator is not an uncontrollable one).
  const double normB = B.norm();
  Matrix AB(n, n + B.cols());
  AB << A, (normB > 0.0 ? normA / normB : 1.0) * B;
  const double normAB = AB.norm();
  Eigen::EigenSolver<Matrix> es(A, false);
  const ComplexVector lambda = es.eigenvalues();
  for (Eigen::Index i = 0; i < n; ++i) {
    const Complex l = lambda(i);
    if (l.real() < -kMarginalRelative * normA) continue;
    ComplexMatrix M = AB.cast<Complex>();
    M.leftCols(n).diagonal().array() -= l;
    if (smallest_singular_value(M) <= kRankRelative * normAB) {
      if (mode) *mode = l;
      return false;
    }
  }
  return true;
}

bool has_imaginary_axis_zero(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B,
                             const Eigen::Ref<const Matrix>& C, const Eigen::Ref<const Matrix>& D,
                             double* omega) {
  const auto n = A.rows(), p = D.rows(), m = D.cols();
  if (n == 0) return false;
  // D = U [Σ V'; 0] with U = [U1 U⊥]: the pencil's column rank is m + rank [Â − sI; U⊥'C],
  // Â = A − B V Σ⁻¹ U1' C.
  Eigen::JacobiSVD<Matrix> svd(D, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Matrix& U = svd.matrixU();
  const Matrix& V = svd.matrixV();
  const Vector& s = svd.singularValues();
  const Matrix Dpinv = V * s.cwiseInverse().asDiagonal() * U.leftCols(m).transpose();
  const Matrix Ahat = A - B * Dpinv * C;
  Matrix Cperp = U.rightCols(p - m).transpose() * C;
  // Scaled to ‖Â‖ so that the relative rank test does not depend on the output's units.
  if (const double nc = Cperp.norm(); nc > 0.0) Cperp *= std::max(Ahat.norm(), 1e-300) / nc;
  Matrix stacked(n + Cperp.rows(), n);
  stacked << Ahat, Cperp;
  const double scale = std::max(stacked.norm(), std::numeric_limits<double>::min());
  const double normAhat = std::max(Ahat.norm(), std::numeric_limits<double>::min());
  Eigen::EigenSolver<Matrix> es(Ahat, false);
  const ComplexVector lambda = es.eigenvalues();
  for (Eigen::Index i = 0; i < n; ++i) {
    const Complex l = lambda(i);
    if (std::abs(l.real()) > kAxisCandidateRelative * normAhat) continue;
    ComplexMatrix M = stacked.cast<Complex>();
    M.topRows(n).diagonal().array() -= Complex(0.0, l.imag());
    if (smallest_singular_value(M) <= kRankRelative * scale) {
      if (omega) *omega = std::abs(l.imag());
      return true;
    }
  }
  return false;
}

AssumptionReport check_rank_assumptions(const GeneralizedPlant& P) {
  AssumptionReport r;
  auto fail = [&r](HinfAssumption a, std::string msg) {
    r.failed = a;
    r.message = "H-infinity assumption violated: " + std::string(to_string(a)) + ": " + msg;
    return r;
  };
  const auto nu = P.nu(), ny = P.ny();
  if (const auto k = numerical_rank(P.D12()); k < nu)
    return fail(HinfAssumption::kD12Rank,
                "rank " + std::to_string(k) + " < ncon = " + std::to_string(nu) + " (D12 is " +
                    std::to_string(P.nz()) + "x" + std::to_string(nu) + ")");
  if (const auto k = numerical_rank(P.D21()); k < ny)
    return fail(HinfAssumption::kD21Rank,
                "rank " + std::to_string(k) + " < nmeas = " + std::to_string(ny) + " (D21 is " +
                    std::to_string(ny) + "x" + std::to_string(P.nw()) + ")");
  return r;
}

AssumptionReport check_hinf_assumptions(const GeneralizedPlant& P) {
  AssumptionReport r = check_rank_assumptions(P);
  if (!r.ok()) return r;
  auto fail = [&r](HinfAssumption a, std::string msg) {
    r.failed = a;
    r.message = "H-infinity assumption violated: " + std::string(to_string(a)) + ": " + msg;
    return r;
  };
  Complex mode;
  if (!is_stabilizable(P.A(), P.B2(), &mode))
    return fail(HinfAssumption::kStabilizable,
                "mode " + complex_string(mode) + " is unstable and uncontrollable from u");
  const Matrix At = P.A().transpose();
  const Matrix C2t = P.C2().transpose();
  if (!is_stabilizable(At, C2t, &mode))
    return fail(HinfAssumption::kDetectable,
                "mode " + complex_string(mode) + " is unstable and unobservable from y");
  double omega = 0.0;
  if (has_imaginary_axis_zero(P.A(), P.B2(), P.C1(), P.D12(), &omega))
    return fail(HinfAssumption::kP12ImaginaryZero,
                "[A - jwI, B2; C1, D12] loses column rank at w = " + fixed_text(omega, 6));
  const Matrix B1t = P.B1().transpose();
  const Matrix D21t = P.D21().transpose();
  if (has_imaginary_axis_zero(At, C2t, B1t, D21t, &omega))
    return fail(HinfAssumption::kP21ImaginaryZero,
                "[A - jwI, B1; C2, D21] loses row rank at w = " + fixed_text(omega, 6));
  return r;
}

}  // namespace maglev::synthesis
