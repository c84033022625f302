#pragma once
/// @file Step 6 of H∞ synthesis: the certificate of a controller, computed on the original plant
/// and independently of the Riccati formulas that produced it: the closed loop
/// T = F_l(P, K) (lti/interconnect.h), its poles and its H∞ norm (norms/hinf_norm.h).
#include <limits>
#include <string>

#include "lti/state_space.h"
#include "synthesis/generalized_plant.h"

namespace maglev::synthesis {

struct ClosedLoopCertificate {
  bool well_posed = false;  ///< I − D22 Dk invertible
  bool stable = false;      ///< every pole in the open left half-plane (open unit disc)
  /// Max real part of the poles; discrete: of ln(z)/Ts, so that < 0 ⇔ stable in both cases.
  double max_pole_real = std::numeric_limits<double>::quiet_NaN();
  double hinf_norm = std::numeric_limits<double>::quiet_NaN();  ///< ‖T‖∞ (peak gain), lower end
  /// Upper end of the norm's bracket: ‖T‖∞ ≤ hinf_norm_upper (norms/hinf_norm.h guarantees
  /// γ̂ ≤ ‖T‖∞ ≤ (1 + 2 tol) γ̂); the certificate compares this one with γ.
  double hinf_norm_upper = std::numeric_limits<double>::quiet_NaN();
  lti::StateSpace closed_loop;
};

/// Closed loop of P with u = K y, its poles and H∞ norm (relative accuracy `norm_tol`).
ClosedLoopCertificate certify_closed_loop(const GeneralizedPlant& P, const lti::StateSpace& K,
                                          double norm_tol = 1e-9);

}  // namespace maglev::synthesis
