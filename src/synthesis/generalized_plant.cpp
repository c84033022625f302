#include "synthesis/generalized_plant.h"

#include <string>

#include "core/checks.h"

namespace maglev::synthesis {

GeneralizedPlant::GeneralizedPlant(lti::StateSpace sys, Eigen::Index nmeas, Eigen::Index ncon)
    : sys_(std::move(sys)), ny_(nmeas), nu_(ncon) {
  constexpr std::string_view where = "GeneralizedPlant";
  demand(ncon >= 1 && ncon < sys_.nu(), where,
         "ncon = " + std::to_string(ncon) + " must be in 1.." + std::to_string(sys_.nu() - 1) +
             " (the plant has " + std::to_string(sys_.nu()) + " inputs, w must not be empty)");
  demand(nmeas >= 1 && nmeas < sys_.ny(), where,
         "nmeas = " + std::to_string(nmeas) + " must be in 1.." + std::to_string(sys_.ny() - 1) +
             " (the plant has " + std::to_string(sys_.ny()) + " outputs, z must not be empty)");
}

GeneralizedPlant GeneralizedPlant::from_blocks(const Matrix& A, const Matrix& B1, const Matrix& B2,
                                               const Matrix& C1, const Matrix& C2,
                                               const Matrix& D11, const Matrix& D12,
                                               const Matrix& D21, const Matrix& D22, double Ts) {
  constexpr std::string_view where = "GeneralizedPlant::from_blocks";
  const auto n = A.rows(), nw = D11.cols(), nz = D11.rows(), nu = D22.cols(), ny = D22.rows();
  demand_shape(B1, n, nw, where, "B1");
  demand_shape(B2, n, nu, where, "B2");
  demand_shape(C1, nz, n, where, "C1");
  demand_shape(C2, ny, n, where, "C2");
  demand_shape(D12, nz, nu, where, "D12");
  demand_shape(D21, ny, nw, where, "D21");
  Matrix B(n, nw + nu), C(nz + ny, n), D(nz + ny, nw + nu);
  B << B1, B2;
  C << C1, C2;
  D << D11, D12, D21, D22;
  return GeneralizedPlant(lti::StateSpace(A, B, C, D, Ts), ny, nu);
}

}  // namespace maglev::synthesis
