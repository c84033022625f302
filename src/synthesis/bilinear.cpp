#include "synthesis/bilinear.h"

#include <cmath>
#include <limits>

namespace maglev::synthesis {
namespace {

// I ± A is treated as singular when its reciprocal condition number is below this: the map's
// matrices would then carry no correct digit.
constexpr double kSingularRcond = 1e3 * std::numeric_limits<double>::epsilon();

// Returns M⁻¹ through an LU factorisation, or nullopt when M is numerically singular.
std::optional<Eigen::PartialPivLU<Matrix>> factor(const Matrix& M) {
  Eigen::PartialPivLU<Matrix> lu(M);
  if (M.rows() > 0 && !(lu.rcond() > kSingularRcond)) return std::nullopt;
  return lu;
}

}  // namespace

std::optional<lti::StateSpace> bilinear_to_continuous(const lti::StateSpace& d) {
  const auto n = d.nx();
  const Matrix I = Matrix::Identity(n, n);
  const auto lu = factor(I + d.A());
  if (!lu) return std::nullopt;
  const double r2 = std::sqrt(2.0);
  const Matrix invB = lu->solve(d.B());  // (I + A)⁻¹ B
  // C (I + A)⁻¹ = ((I + A)ᵀ⁻¹ Cᵀ)ᵀ
  const Matrix Cinv = d.C() * lu->inverse();
  Matrix Ac = lu->solve(d.A() - I);
  return lti::StateSpace(std::move(Ac), r2 * invB, r2 * Cinv, d.D() - d.C() * invB, 0.0);
}

std::optional<lti::StateSpace> bilinear_to_discrete(const lti::StateSpace& c, double Ts) {
  const auto n = c.nx();
  const Matrix I = Matrix::Identity(n, n);
  const auto lu = factor(I - c.A());
  if (!lu) return std::nullopt;
  const double r2 = std::sqrt(2.0);
  const Matrix invB = lu->solve(c.B());
  const Matrix Cinv = c.C() * lu->inverse();
  Matrix Ad = lu->solve(I + c.A());
  return lti::StateSpace(std::move(Ad), r2 * invB, r2 * Cinv, c.D() + c.C() * invB, Ts);
}

}  // namespace maglev::synthesis
