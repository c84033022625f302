#include "synthesis/hinf_riccati.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/number_text.h"
#include "mateq/hamiltonian_riccati.h"
#include "mateq/schur.h"

namespace maglev::synthesis {
namespace {

// The stable subspace of a Hamiltonian is Lagrangian: with an orthonormal basis [U11; U21],
// U11ᵀU21 = U21ᵀU11 (equivalently X = U21 U11⁻¹ symmetric). Measured on the orthonormal basis the
// defect is scale-free; rounding leaves about ε·‖H‖/sep, while eigenvalues on the imaginary axis
// split by rounding into a "stable" and an "unstable" half leave a defect of order one.
constexpr double kMaxLagrangianDefect = 1e-8;
// An eigenvalue with |Re λ| ≤ kAxisTolerance·‖H‖₁ counts as on the axis: a few hundred roundings.
// The Lagrangian test above is what catches axis eigenvalues split by rounding; this one only
// refuses what cannot be resolved at all, so that genuinely slow modes (the DC-motor case at
// 2e-7) stay feasible.
constexpr double kAxisTolerance = 1e2 * std::numeric_limits<double>::epsilon();
// The absolute accuracy of the orthonormal basis, relative to 1: a few hundred roundings per
// dimension.
constexpr double kBasisNoise = 1e3 * std::numeric_limits<double>::epsilon();

}  // namespace

HamiltonianSolution stabilizing_riccati(const Matrix& A, const Matrix& G, const Matrix& Q) {
  const auto n = A.rows();
  HamiltonianSolution r;
  if (n == 0) {
    r.ok = true;
    r.X = r.U1 = r.U2 = r.T = Matrix(0, 0);
    r.axis_distance = std::numeric_limits<double>::infinity();
    return r;
  }
  const double gn = G.cwiseAbs().colwise().sum().maxCoeff();
  const double qn = Q.cwiseAbs().colwise().sum().maxCoeff();
  const double an = A.cwiseAbs().colwise().sum().maxCoeff();
  double scale = 1.0;
  if (gn > 0.0 && qn > 0.0)
    scale = std::sqrt(gn / qn);
  else if (gn > 0.0 && an > 0.0)
    scale = gn / an;
  else if (qn > 0.0 && an > 0.0)
    scale = an / qn;
  if (!(std::isfinite(scale) && scale > 0.0)) scale = 1.0;
  // Power of two: the scaling is then exact.
  scale = std::exp2(std::round(std::log2(scale)));
  Matrix H(2 * n, 2 * n);
  H << A, -G / scale, -scale * Q, -A.transpose();
  if (!H.allFinite()) {
    r.why = "Hamiltonian not finite";
    return r;
  }
  const mateq::OrderedSchur s = mateq::ordered_schur(H, mateq::TimeDomain::kContinuous);
  if (s.status != Status::kSolved) {
    r.why = s.message;
    return r;
  }
  const double hnorm =
      std::max(H.cwiseAbs().colwise().sum().maxCoeff(), std::numeric_limits<double>::min());
  double margin = std::numeric_limits<double>::infinity();
  for (Eigen::Index j = 0; j < s.eigenvalues.size(); ++j)
    margin = std::min(margin, std::abs(s.eigenvalues(j).real()) / hnorm);
  r.axis_distance = margin;
  r.signed_axis_measure = margin * margin;
  if (margin <= kAxisTolerance) {
    std::vector<double> on_axis;
    for (Eigen::Index j = 0; j < s.eigenvalues.size(); ++j)
      if (std::abs(s.eigenvalues(j).real()) / hnorm <= kAxisTolerance &&
          s.eigenvalues(j).imag() >= 0.0)
        on_axis.push_back(s.eigenvalues(j).imag() / hnorm);
    std::sort(on_axis.begin(), on_axis.end());
    double gap = std::numeric_limits<double>::infinity();
    for (std::size_t k = 1; k < on_axis.size(); ++k)
      gap = std::min(gap, on_axis[k] - on_axis[k - 1]);
    // A single axis eigenvalue in the upper half (a pair ±jω split at the origin) counts with
    // its distance to its mirror image.
    if (!on_axis.empty()) gap = std::min(gap, 2.0 * on_axis.front());
    r.signed_axis_measure =
        std::isfinite(gap) ? -0.25 * gap * gap : std::numeric_limits<double>::quiet_NaN();
    r.why =
        "eigenvalue on the imaginary axis (relative distance " + significant_text(margin, 3) + ")";
    return r;
  }
  if (s.selected != n) {
    r.why = std::to_string(s.selected) + " stable eigenvalues instead of " + std::to_string(n);
    return r;
  }
  const Matrix U11 = s.U.topLeftCorner(n, n);
  const Matrix U21 = s.U.bottomLeftCorner(n, n);
  const Matrix W = U11.transpose() * U21;
  const double defect = (W - W.transpose()).norm();
  if (!(defect <= kMaxLagrangianDefect)) {
    r.why = "stable subspace not Lagrangian (defect " + significant_text(defect, 3) +
            "): eigenvalues on the imaginary axis";
    return r;
  }
  Eigen::PartialPivLU<Matrix> lu(U11.transpose());
  const double rcond = lu.rcond();
  if (!(rcond > mateq::kDefaultMinRcondU11 * static_cast<double>(n))) {
    r.why = "U11 singular (rcond " + significant_text(rcond, 3) + ")";
    return r;
  }
  const Matrix X = lu.solve(U21.transpose()).transpose();
  if (!X.allFinite()) {
    r.why = "X not finite";
    return r;
  }
  r.ok = true;
  r.X = (0.5 / scale) * (X + X.transpose());
  r.U1 = U11;
  r.U2 = U21 / scale;
  r.T = s.T.topLeftCorner(n, n);
  r.noise_floor = kBasisNoise * static_cast<double>(n) / (rcond * scale);
  return r;
}

}  // namespace maglev::synthesis
