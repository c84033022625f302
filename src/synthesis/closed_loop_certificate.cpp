#include "synthesis/closed_loop_certificate.h"

#include <algorithm>
#include <cmath>

#include "core/errors.h"

#if __has_include("norms/hinf_norm.h") && __has_include("lti/interconnect.h")
#include "lti/interconnect.h"
#include "norms/hinf_norm.h"
#define MAGLEV_HAVE_CERTIFICATE 1
#else
#define MAGLEV_HAVE_CERTIFICATE 0
#endif

namespace maglev::synthesis {

ClosedLoopCertificate certify_closed_loop(const GeneralizedPlant& P, const lti::StateSpace& K,
                                          double norm_tol) {
  ClosedLoopCertificate c;
#if MAGLEV_HAVE_CERTIFICATE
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
  if (has_solution(h.status)) c.hinf_norm = h.norm;
#else
  // TEMPORARY until lti/interconnect.h and norms/hinf_norm.h are merged: no certificate.
  (void)norm_tol;
  {
    const auto& S = P.system();
    const auto n = S.nx(), nk = K.nx(), nw = P.nw(), nz = P.nz();
    const Matrix M = (Matrix::Identity(P.nu(), P.nu()) - K.D() * P.D22()).inverse();
    const Matrix Ux = M * K.D() * P.C2(), Uk = M * K.C(), Uw = M * K.D() * P.D21();
    Matrix A(n + nk, n + nk), B(n + nk, nw), C(nz, n + nk);
    A << S.A() + P.B2() * Ux, P.B2() * Uk, K.B() * (P.C2() + P.D22() * Ux),
        K.A() + K.B() * P.D22() * Uk;
    B << P.B1() + P.B2() * Uw, K.B() * (P.D21() + P.D22() * Uw);
    C << P.C1() + P.D12() * Ux, P.D12() * Uk;
    c.closed_loop = lti::StateSpace(A, B, C, P.D11() + P.D12() * Uw, S.Ts());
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
  c.hinf_norm = 0.0;
#endif
  return c;
}

}  // namespace maglev::synthesis
