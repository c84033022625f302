#include "synthesis/hinf_normalization.h"

#include <cmath>
#include <limits>

#include "lti/analysis.h"

namespace maglev::synthesis {
namespace {

// I + D̃22 D̃k is singular when its reciprocal condition number is below this (the loop would not
// be well-posed in double precision).
constexpr double kIllPosedRcond = 1e3 * std::numeric_limits<double>::epsilon();

}  // namespace

NormalizedPlant normalize_plant(const GeneralizedPlant& P, bool balance) {
  const auto n = P.nx(), nw = P.nw(), nu = P.nu(), nz = P.nz(), ny = P.ny();
  // D12 = U S Vᵀ (U full, first nu columns span the range). Put the range last: U12 = [U⊥ U1].
  Eigen::JacobiSVD<Matrix> s12(P.D12(), Eigen::ComputeFullU | Eigen::ComputeFullV);
  Matrix U12(nz, nz);
  U12 << s12.matrixU().rightCols(nz - nu), s12.matrixU().leftCols(nu);
  const Matrix u_from = s12.matrixV() * s12.singularValues().cwiseInverse().asDiagonal();
  // D21 = U S Vᵀ (V full, first ny columns span the row space). V21 = [V⊥ V1].
  Eigen::JacobiSVD<Matrix> s21(P.D21(), Eigen::ComputeFullU | Eigen::ComputeFullV);
  Matrix V21(nw, nw);
  V21 << s21.matrixV().rightCols(nw - ny), s21.matrixV().leftCols(ny);
  const Matrix y_to = s21.singularValues().cwiseInverse().asDiagonal() * s21.matrixU().transpose();

  Vector t = Vector::Ones(n);
  if (balance) t = lti::balancing_scaling(P.A(), P.system().B(), P.system().C());
  const Vector tinv = t.cwiseInverse();
  const Matrix A = tinv.asDiagonal() * P.A() * t.asDiagonal();
  const Matrix B1 = tinv.asDiagonal() * P.B1() * V21;
  const Matrix B2 = tinv.asDiagonal() * P.B2() * u_from;
  const Matrix C1 = U12.transpose() * P.C1() * t.asDiagonal();
  const Matrix C2 = y_to * P.C2() * t.asDiagonal();
  const Matrix D11 = U12.transpose() * P.D11() * V21;
  Matrix D12 = Matrix::Zero(nz, nu);
  D12.bottomRows(nu).setIdentity();
  Matrix D21 = Matrix::Zero(ny, nw);
  D21.rightCols(ny).setIdentity();
  const Matrix D22 = y_to * P.D22() * u_from;
  return NormalizedPlant{
      GeneralizedPlant::from_blocks(A, B1, B2, C1, C2, D11, D12, D21, Matrix::Zero(ny, nu)), D22,
      u_from, y_to, t};
}

std::optional<lti::StateSpace> recover_controller(const NormalizedPlant& N,
                                                  const lti::StateSpace& K0) {
  const Matrix& D22 = N.D22;
  const auto nu = K0.ny();
  // ỹ0 = ỹ − D̃22 ũ, ũ = K̃0 ỹ0. With M = (I + D̃k D̃22)⁻¹:
  //   ũ = M (C̃k x_k + D̃k ỹ),  ẋ_k = (Ãk − B̃k D̃22 M C̃k) x_k + B̃k (I − D̃22 M D̃k) ỹ.
  Matrix Ak = K0.A(), Bk = K0.B(), Ck = K0.C(), Dk = K0.D();
  if (D22.norm() > 0.0) {
    Eigen::PartialPivLU<Matrix> lu(Matrix::Identity(nu, nu) + Dk * D22);
    if (!(lu.rcond() > kIllPosedRcond)) return std::nullopt;
    const Matrix MCk = lu.solve(Ck), MDk = lu.solve(Dk);
    Ak = Ak - Bk * D22 * MCk;
    Bk = Bk - Bk * D22 * MDk;
    Ck = MCk;
    Dk = MDk;
  }
  return lti::StateSpace(Ak, Bk * N.y_to_normalized, N.u_from_normalized * Ck,
                         N.u_from_normalized * Dk * N.y_to_normalized, 0.0);
}

Matrix unscale_x(const NormalizedPlant& N, const Matrix& Xs) {
  const Vector tinv = N.state_scaling.cwiseInverse();
  return tinv.asDiagonal() * Xs * tinv.asDiagonal();
}

Matrix unscale_y(const NormalizedPlant& N, const Matrix& Ys) {
  return N.state_scaling.asDiagonal() * Ys * N.state_scaling.asDiagonal();
}

}  // namespace maglev::synthesis
