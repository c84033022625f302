#include "synthesis/hinf_gamma_feasibility.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <Eigen/SVD>

#include "core/number_text.h"
#include "synthesis/hinf_riccati.h"

namespace maglev::synthesis {
namespace {

// X ⪰ 0 to working accuracy: λ_min(X) ≥ −kPsdRelative·λ_max(X) − (noise floor). X from an
// invariant subspace carries relative errors of about ε·cond(U11); 1e-8 (√ε) accepts a genuine
// PSD X with zero eigenvalues (uncontrollable modes) and rejects an indefinite one, whose negative
// eigenvalue is of the order of its positive ones near the feasibility boundary.
constexpr double kPsdRelative = 1e-8;

struct Partition {
  Eigen::Index n, nw, nu, nz, ny;
};

Partition partition(const GeneralizedPlant& P) { return {P.nx(), P.nw(), P.nu(), P.nz(), P.ny()}; }

// Smallest and largest eigenvalue of the symmetric part of X, and a factor S with SᵀS = X⁺ (X
// with its negative eigenvalues dropped), used for ρ(XY) = λ_max(S Y Sᵀ).
struct SymmetricFactor {
  double lambda_min = 0.0, lambda_max = 0.0;
  Matrix S;
};

// With `factor` false only the extreme eigenvalues (S left empty): Y's definiteness test needs
// no factor.
SymmetricFactor symmetric_factor(const Matrix& X, bool factor = true) {
  SymmetricFactor f;
  if (X.rows() == 0) return f;
  Eigen::SelfAdjointEigenSolver<Matrix> es(
      0.5 * (X + X.transpose()), factor ? Eigen::ComputeEigenvectors : Eigen::EigenvaluesOnly);
  const Vector& d = es.eigenvalues();
  f.lambda_min = d(0);
  f.lambda_max = d(d.size() - 1);
  if (factor) f.S = d.cwiseMax(0.0).cwiseSqrt().asDiagonal() * es.eigenvectors().transpose();
  return f;
}

bool is_psd(const SymmetricFactor& f, double noise) {
  return f.lambda_min >= -(kPsdRelative * std::max(f.lambda_max, 0.0) + noise);
}

double reciprocal_extreme(const SymmetricFactor& f, bool psd) {
  const double l = psd ? f.lambda_max : f.lambda_min;
  return l != 0.0 ? 1.0 / l : std::numeric_limits<double>::quiet_NaN();
}

// The size a Riccati solution has when its data are not cancelling: ‖Q0‖ over the rate scale of
// the equation, Q0 = C1ᵀC1 (X) or B1B1ᵀ (Y) before the R⁻¹ terms are subtracted. When those terms
// cancel Q0 (X or Y is then zero), the computed solution is rounding of this size; X(γ) only
// grows as γ falls and loses definiteness through infinity (Zhou et al. §16.9), never through a
// small negative eigenvalue, so a floor of kPsdRelative times this scale cannot admit a genuinely
// indefinite X.
double natural_scale(const Matrix& Q0, const Matrix& A, const Matrix& G) {
  const double q = Q0.norm();
  const double rate = std::max({A.norm(), std::sqrt(q * G.norm()), 1e-300});
  return q / rate;
}

// D̂11 = −D1121 D1111ᵀ(γ²I − D1111 D1111ᵀ)⁻¹ D1112 − D1122 (Zhou, Doyle & Glover Thm 17.1).
Matrix central_feedthrough(const GeneralizedPlant& P, double gamma) {
  const auto [n, nw, nu, nz, ny] = partition(P);
  (void)n;
  const auto D11 = P.D11();
  const Matrix D1111 = D11.topLeftCorner(nz - nu, nw - ny);
  const Matrix D1112 = D11.topRightCorner(nz - nu, ny);
  const Matrix D1121 = D11.bottomLeftCorner(nu, nw - ny);
  const Matrix D1122 = D11.bottomRightCorner(nu, ny);
  Matrix Dk = -D1122;
  if (D1111.rows() > 0 && D1121.size() > 0 && D1112.size() > 0) {
    Matrix M = -D1111 * D1111.transpose();
    M.diagonal().array() += gamma * gamma;
    Dk -= D1121 * D1111.transpose() * M.partialPivLu().solve(D1112);
  }
  return Dk;
}

}  // namespace

std::string_view to_string(GammaFailure f) {
  switch (f) {
    case GammaFailure::kNone:
      return "feasible";
    case GammaFailure::kParrott:
      return "gamma at or below the Parrott bound of D11";
    case GammaFailure::kXHamiltonian:
      return "no stabilising X (Hamiltonian H)";
    case GammaFailure::kXIndefinite:
      return "X is not positive semidefinite";
    case GammaFailure::kYHamiltonian:
      return "no stabilising Y (Hamiltonian J)";
    case GammaFailure::kYIndefinite:
      return "Y is not positive semidefinite";
    case GammaFailure::kCoupling:
      return "rho(XY) >= gamma^2";
  }
  return "unknown";
}

double indicator(const GammaTest& t, GammaFailure failure) {
  switch (failure) {
    case GammaFailure::kXHamiltonian:
      return t.x_axis;
    case GammaFailure::kXIndefinite:
      return t.x_psd;
    case GammaFailure::kYHamiltonian:
      return t.y_axis;
    case GammaFailure::kYIndefinite:
      return t.y_psd;
    case GammaFailure::kCoupling:
      return std::isfinite(t.coupling) && t.coupling > 0.0
                 ? 1.0 / t.coupling - 1.0
                 : std::numeric_limits<double>::quiet_NaN();
    default:
      return std::numeric_limits<double>::quiet_NaN();
  }
}

double parrott_bound(const GeneralizedPlant& P) {
  const auto [n, nw, nu, nz, ny] = partition(P);
  (void)n;
  const auto D11 = P.D11();
  const Matrix top = D11.topRows(nz - nu);    // [D1111 D1112]
  const Matrix left = D11.leftCols(nw - ny);  // [D1111; D1121]
  double b = 0.0;
  if (top.size() > 0) b = std::max(b, Eigen::JacobiSVD<Matrix>(top).singularValues()(0));
  if (left.size() > 0) b = std::max(b, Eigen::JacobiSVD<Matrix>(left).singularValues()(0));
  return b;
}

GammaTest test_gamma(const GeneralizedPlant& P, double gamma) {
  return test_gamma(P, gamma, parrott_bound(P));
}

GammaTest test_gamma(const GeneralizedPlant& P, double gamma, double parrott) {
  const auto [n, nw, nu, nz, ny] = partition(P);
  GammaTest t;
  t.gamma = gamma;
  const double g2 = gamma * gamma;
  auto fail = [&t](GammaFailure f, const std::string& detail) {
    t.failure = f;
    t.message = std::string(to_string(f)) + (detail.empty() ? "" : ": " + detail);
    return t;
  };
  if (!(gamma > parrott)) return fail(GammaFailure::kParrott, "");
  const Matrix& A = P.A();
  const Matrix& B = P.system().B();
  const Matrix& C = P.system().C();
  const auto C1 = P.C1();
  const auto B1 = P.B1();

  // X: R = D1•ᵀD1• − diag(γ²I, 0); Riccati data Ā = A − BR⁻¹D1•ᵀC1, G = BR⁻¹Bᵀ,
  // Q̄ = C1ᵀ(I − D1•R⁻¹D1•ᵀ)C1.
  const Matrix D1r = P.system().D().topRows(nz);  // [D11 D12]
  Matrix R = D1r.transpose() * D1r;
  R.topLeftCorner(nw, nw).diagonal().array() -= g2;
  Eigen::PartialPivLU<Matrix> Rlu(R);
  const Matrix RiDC = Rlu.solve(D1r.transpose() * C1);  // R⁻¹ D1•ᵀ C1
  const Matrix RiBt = Rlu.solve(B.transpose());         // R⁻¹ Bᵀ
  const Matrix Ax = A - B * RiDC;
  const Matrix Gx = B * RiBt;
  const Matrix C1tC1 = C1.transpose() * C1;
  const Matrix Qx = C1tC1 - (C1.transpose() * D1r) * RiDC;
  HamiltonianSolution xs =
      stabilizing_riccati(Ax, 0.5 * (Gx + Gx.transpose()), 0.5 * (Qx + Qx.transpose()));
  t.x_axis = xs.signed_axis_measure;
  if (!xs.ok) return fail(GammaFailure::kXHamiltonian, xs.why);
  const SymmetricFactor fx = symmetric_factor(xs.X);
  const bool x_psd =
      is_psd(fx, std::max(xs.noise_floor, kPsdRelative * natural_scale(C1tC1, Ax, Gx)));
  t.x_psd = reciprocal_extreme(fx, x_psd);
  if (!x_psd)
    return fail(GammaFailure::kXIndefinite,
                "lambda_min(X) = " + significant_text(fx.lambda_min, 6) +
                    ", lambda_max(X) = " + significant_text(fx.lambda_max, 6));

  // Y: R̃ = D•1D•1ᵀ − diag(γ²I, 0); dual data Ā = Aᵀ − CᵀR̃⁻¹D•1B1ᵀ, G = CᵀR̃⁻¹C,
  // Q̄ = B1(I − D•1ᵀR̃⁻¹D•1)B1ᵀ.
  const Matrix Dc1 = P.system().D().leftCols(nw);  // [D11; D21]
  Matrix Rt = Dc1 * Dc1.transpose();
  Rt.topLeftCorner(nz, nz).diagonal().array() -= g2;
  Eigen::PartialPivLU<Matrix> Rtlu(Rt);
  const Matrix RtiDB = Rtlu.solve(Dc1 * B1.transpose());  // R̃⁻¹ D•1 B1ᵀ
  const Matrix RtiC = Rtlu.solve(C);                      // R̃⁻¹ C
  const Matrix Ay = A.transpose() - C.transpose() * RtiDB;
  const Matrix Gy = C.transpose() * RtiC;
  const Matrix B1B1t = B1 * B1.transpose();
  const Matrix Qy = B1B1t - (B1 * Dc1.transpose()) * RtiDB;
  HamiltonianSolution ys =
      stabilizing_riccati(Ay, 0.5 * (Gy + Gy.transpose()), 0.5 * (Qy + Qy.transpose()));
  t.y_axis = ys.signed_axis_measure;
  if (!ys.ok) return fail(GammaFailure::kYHamiltonian, ys.why);
  const SymmetricFactor fy = symmetric_factor(ys.X, false);
  const bool y_psd =
      is_psd(fy, std::max(ys.noise_floor, kPsdRelative * natural_scale(B1B1t, Ay, Gy)));
  t.y_psd = reciprocal_extreme(fy, y_psd);
  if (!y_psd)
    return fail(GammaFailure::kYIndefinite,
                "lambda_min(Y) = " + significant_text(fy.lambda_min, 6) +
                    ", lambda_max(Y) = " + significant_text(fy.lambda_max, 6));

  t.X = std::move(xs.X);
  t.Y = std::move(ys.X);
  // ρ(XY) = λ_max(S Y Sᵀ) with SᵀS = X: XY is similar to a PSD matrix, so its spectral radius is
  // a symmetric eigenvalue, computed stably.
  double rho = 0.0;
  if (n > 0) {
    const Matrix M = fx.S * t.Y * fx.S.transpose();
    rho = Eigen::SelfAdjointEigenSolver<Matrix>(0.5 * (M + M.transpose()), Eigen::EigenvaluesOnly)
              .eigenvalues()
              .maxCoeff();
    rho = std::max(rho, 0.0);
  }
  t.coupling = rho / g2;
  t.X1 = std::move(xs.U1);
  t.X2 = std::move(xs.U2);
  t.TX = std::move(xs.T);
  t.Y1 = std::move(ys.U1);
  t.Y2 = std::move(ys.U2);
  t.Ft = -(RiDC * t.X1 + RiBt * t.X2);
  t.Lt = -(RtiDB * t.Y1 + RtiC * t.Y2).transpose();
  if (!(t.coupling < 1.0))
    return fail(GammaFailure::kCoupling, "rho(XY)/gamma^2 = " + significant_text(t.coupling, 6));
  return t;
}

lti::StateSpace central_controller(const GeneralizedPlant& P, const GammaTest& t) {
  const auto [n, nw, nu, nz, ny] = partition(P);
  const double g2 = t.gamma * t.gamma;
  const Matrix F12 = t.Ft.middleRows(nw - ny, ny);
  const Matrix F2 = t.Ft.bottomRows(nu);
  const Matrix L12 = t.Lt.middleCols(nz - nu, nu);
  const Matrix L2 = t.Lt.rightCols(ny);
  const Matrix Dk = central_feedthrough(P, t.gamma);
  Matrix E = t.Y1.transpose() * t.X1 - (t.Y2.transpose() * t.X2) / g2;
  Eigen::PartialPivLU<Matrix> Elu(E);
  const Matrix M = -L2 + (t.Y1.transpose() * P.B2() + L12) * Dk;
  const Matrix Nm = P.C2() * t.X1 + F12;
  const Matrix Bk = Elu.solve(M);
  const Matrix Ak = t.TX - Bk * Nm;
  const Matrix Ck = F2 - Dk * Nm;
  return lti::StateSpace(Ak, Bk, Ck, Dk, 0.0);
}

namespace {

// The explicit central controller as a descriptor system E ẋ = Ad x + Bd y, u = Cd x + Dd y with
// E = Z⁻¹ = I − γ⁻²YX (plant coordinates; F = F̃X1⁻¹, L = Y1⁻ᵀL̃); nullopt when X1 or Y1 is
// singular to working precision (the LU's reciprocal condition estimate below n·ε).
struct ExplicitDescriptor {
  Matrix E, Ad, Bd, Cd, Dd;
  Matrix AF, C2F;  // A + BF and C2 + F12
};

std::optional<ExplicitDescriptor> explicit_descriptor(const GeneralizedPlant& P,
                                                      const GammaTest& t) {
  const auto [n, nw, nu, nz, ny] = partition(P);
  const double min_rcond = static_cast<double>(n) * std::numeric_limits<double>::epsilon();
  const Eigen::PartialPivLU<Matrix> x1(t.X1.transpose()), y1(t.Y1.transpose());
  if (!(x1.rcond() > min_rcond) || !(y1.rcond() > min_rcond)) return std::nullopt;
  const Matrix F = x1.solve(t.Ft.transpose()).transpose();  // F = F̃ X1⁻¹
  const Matrix L = y1.solve(t.Lt);                          // L = Y1⁻ᵀ L̃
  ExplicitDescriptor d;
  d.Dd = central_feedthrough(P, t.gamma);
  d.E = -(t.Y * t.X) / (t.gamma * t.gamma);
  d.E.diagonal().array() += 1.0;
  d.C2F = P.C2() + F.middleRows(nw - ny, ny);
  d.Bd = -L.rightCols(ny) + (P.B2() + L.middleCols(nz - nu, nu)) * d.Dd;
  d.AF = P.A() + P.system().B() * F;
  d.Ad = d.E * d.AF - d.Bd * d.C2F;
  d.Cd = F.bottomRows(nu) - d.Dd * d.C2F;
  return d;
}

}  // namespace

std::optional<lti::StateSpace> central_controller_explicit(const GeneralizedPlant& P,
                                                           const GammaTest& t) {
  const auto [n, nw, nu, nz, ny] = partition(P);
  if (n == 0)
    return lti::StateSpace(Matrix(0, 0), Matrix(0, ny), Matrix(nu, 0),
                           central_feedthrough(P, t.gamma), 0.0);
  const std::optional<ExplicitDescriptor> d = explicit_descriptor(P, t);
  if (!d) return std::nullopt;
  // Singular to working precision: the LU's reciprocal condition estimate below n·ε.
  const double min_rcond = static_cast<double>(n) * std::numeric_limits<double>::epsilon();
  const Eigen::PartialPivLU<Matrix> z(d->E);  // Z⁻¹
  if (!(z.rcond() > min_rcond)) return std::nullopt;
  const Matrix Bk = z.solve(d->Bd);
  const Matrix Ak = d->AF - Bk * d->C2F;
  const Matrix& Ck = d->Cd;
  lti::StateSpace K(Ak, Bk, Ck, d->Dd, 0.0);
  if (!K.A().allFinite() || !K.B().allFinite() || !K.C().allFinite()) return std::nullopt;
  return K;
}

std::optional<lti::StateSpace> central_controller_residualized(const GeneralizedPlant& P,
                                                               const GammaTest& t,
                                                               double relative_threshold) {
  if (P.nx() == 0) return std::nullopt;
  const std::optional<ExplicitDescriptor> d = explicit_descriptor(P, t);
  if (!d) return std::nullopt;
  // E = U Σ Vᵀ, singular values descending; the last k (below the threshold relative to ‖E‖)
  // are the fast directions.
  const Eigen::JacobiSVD<Matrix> svd(d->E, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Vector& s = svd.singularValues();
  const Eigen::Index n = s.size();
  Eigen::Index r = n;
  while (r > 0 && !(s(r - 1) > relative_threshold * s(0))) --r;
  if (r == n || r == 0) return std::nullopt;
  const Eigen::Index k = n - r;
  // ξ = Vᵀx, equations premultiplied by Uᵀ: Σ ξ̇ = Ã ξ + B̃ y, u = C̃ ξ + Dd y; the fast block's
  // equation (Σ2 set to zero) solved for ξ2 = −Ã22⁻¹(Ã21 ξ1 + B̃2 y).
  const Matrix At = svd.matrixU().transpose() * d->Ad * svd.matrixV();
  const Matrix Bt = svd.matrixU().transpose() * d->Bd;
  const Matrix Ct = d->Cd * svd.matrixV();
  const Eigen::PartialPivLU<Matrix> a22(At.bottomRightCorner(k, k));
  const double min_rcond = static_cast<double>(n) * std::numeric_limits<double>::epsilon();
  if (!(a22.rcond() > min_rcond)) return std::nullopt;
  const Matrix G = a22.solve(At.bottomLeftCorner(k, r));  // Ã22⁻¹ Ã21
  const Matrix H = a22.solve(Bt.bottomRows(k));           // Ã22⁻¹ B̃2
  const Vector inv_s1 = s.head(r).cwiseInverse();
  const Matrix Ar = inv_s1.asDiagonal() * (At.topLeftCorner(r, r) - At.topRightCorner(r, k) * G);
  const Matrix Br = inv_s1.asDiagonal() * (Bt.topRows(r) - At.topRightCorner(r, k) * H);
  const Matrix Cr = Ct.leftCols(r) - Ct.rightCols(k) * G;
  const Matrix Dr = d->Dd - Ct.rightCols(k) * H;
  lti::StateSpace K(Ar, Br, Cr, Dr, 0.0);
  if (!K.A().allFinite() || !K.B().allFinite() || !K.C().allFinite() || !K.D().allFinite())
    return std::nullopt;
  return K;
}

}  // namespace maglev::synthesis
