#pragma once
// Test helpers for H∞ synthesis: the certificate of a controller computed independently of the
// synthesis — the closed loop by lti::lft, its poles by Eigen's eigenvalue solver, its peak gain
// both by norms::hinf_norm (Hamiltonian level sets) and by a dense frequency grid of σ̄.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <filesystem>
#include <string>

#include "core/json_io.h"
#include "lti/interconnect.h"
#include "lti/system_json.h"
#include "norms/hinf_norm.h"
#include "synthesis/generalized_plant.h"
#include "synthesis/hinf_synthesis.h"

namespace maglev::synthesis::test {

// σ̄(T(jω)) by a dense complex LU solve in long double (ω = ∞: σ̄(D)).
inline double sigma_max_extended(const lti::StateSpace& T, double w) {
  using CL = std::complex<long double>;
  using MCL = Eigen::Matrix<CL, Eigen::Dynamic, Eigen::Dynamic>;
  MCL G = T.D().cast<long double>().cast<CL>();
  if (T.nx() > 0 && std::isfinite(w)) {
    const CL z = T.is_discrete() ? std::polar(1.0L, static_cast<long double>(w * T.Ts()))
                                 : CL(0.0L, static_cast<long double>(w));
    MCL M = -T.A().cast<long double>().cast<CL>();
    M.diagonal().array() += z;
    G += T.C().cast<long double>().cast<CL>() *
         M.partialPivLu().solve(T.B().cast<long double>().cast<CL>());
  }
  if (G.size() == 0) return 0.0;
  return static_cast<double>(Eigen::JacobiSVD<MCL>(G).singularValues()(0));
}

struct IndependentCertificate {
  bool stable = false;
  double max_pole = 0.0;  // max Re λ (continuous) or max |λ| − 1 (discrete)
  double norm = 0.0;      // norms::hinf_norm
  double norm_frequency = 0.0;
  // σ̄ at norm_frequency re-evaluated by a dense solve in extended precision (long double): the
  // closed loops next to an optimum can be so ill-conditioned (the DC motor: poles from −2e-7 to
  // −3e6) that σ̄ computed in double is off in the 5th digit; this value tells whether a norm
  // above γ is the controller's or the evaluation's.
  double norm_extended = 0.0;
  double grid_peak = 0.0;  // max σ̄ over a log grid and the poles' frequencies
  double grid_peak_frequency = 0.0;
  // σ̄ at grid_peak_frequency in extended precision (as norm_extended).
  double grid_peak_extended = 0.0;
};

inline IndependentCertificate independent_certificate(const GeneralizedPlant& P,
                                                      const lti::StateSpace& K) {
  IndependentCertificate c;
  const lti::StateSpace T = lti::lft(P.system(), K, P.ny(), P.nu());
  c.max_pole = -1e300;
  if (T.nx() > 0) {
    const ComplexVector ev = Eigen::EigenSolver<Matrix>(T.A(), false).eigenvalues();
    for (Eigen::Index i = 0; i < ev.size(); ++i)
      c.max_pole = std::max(c.max_pole, T.is_discrete() ? std::abs(ev(i)) - 1.0 : ev(i).real());
  }
  c.stable = c.max_pole < 0.0;
  norms::HinfNormOptions o;
  o.tol = 1e-8;
  const norms::HinfNormResult h = norms::hinf_norm(T, o);
  c.norm = h.norm;
  c.norm_frequency = h.frequency;
  c.norm_extended = sigma_max_extended(T, h.frequency);
  const double wmax = T.is_discrete() ? M_PI / T.Ts() : 1e5;
  for (int i = 0; i <= 400; ++i) {
    const double w = T.is_discrete() ? wmax * i / 400.0 : 1e-4 * std::pow(wmax / 1e-4, i / 400.0);
    const double g = norms::sigma_max_at(T, w);
    if (g > c.grid_peak) c.grid_peak = g, c.grid_peak_frequency = w;
  }
  c.grid_peak_extended = sigma_max_extended(T, c.grid_peak_frequency);
  return c;
}

inline std::string data_dir(const std::string& sub) {
  return std::string(MAGLEV_TEST_DATA) + "/" + sub;
}

}  // namespace maglev::synthesis::test
