#include "synthesis/closed_loop_certificate.h"

#include <algorithm>
#include <cmath>

#include "core/errors.h"
#include "lti/interconnect.h"
#include "norms/hinf_norm.h"

namespace maglev::synthesis {

ClosedLoopCertificate certify_closed_loop(const GeneralizedPlant& P, const lti::StateSpace& K,
                                          double norm_tol) {
  ClosedLoopCertificate c;
  try {
    c.closed_loop = lti::lft(P.system(), K, P.ny(), P.nu());
  } catch (const InvalidInput&) {
    return c;  // not well-posed
  }
  c.well_posed = true;
  const Matrix& A = c.closed_loop.A();
  c.max_pole_real = -std::numeric_limits<double>::infinity();
  if (A.rows() > 0) {
    const ComplexVector p = Eigen::EigenSolver<Matrix>(A, false).eigenvalues();
    for (Eigen::Index i = 0; i < p.size(); ++i) {
      const double re = P.is_discrete() ? std::log(std::abs(p(i))) / P.Ts() : p(i).real();
      c.max_pole_real = std::max(c.max_pole_real, re);
    }
  }
  c.stable = c.max_pole_real < 0.0;
  norms::HinfNormOptions o;
  o.tol = norm_tol;
  const norms::HinfNormResult h = norms::hinf_norm(c.closed_loop, o);
  if (has_solution(h.status)) {
    c.hinf_norm = h.norm;
    c.hinf_norm_upper = h.norm * (1.0 + 2.0 * norm_tol);  // hinf_norm's guaranteed bracket
  }
  return c;
}

}  // namespace maglev::synthesis
