#pragma once
// Test helpers for H∞ synthesis: the certificate of a controller computed independently of the
// synthesis — the closed loop by lti::lft, its poles by Eigen's eigenvalue solver, its peak gain
// both by norms::hinf_norm (Hamiltonian level sets) and by a dense frequency grid of σ̄.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include "core/json_io.h"
#include "lti/interconnect.h"
#include "lti/system_json.h"
#include "norms/hinf_norm.h"
#include "synthesis/generalized_plant.h"
#include "synthesis/hinf_synthesis.h"

namespace maglev::synthesis::test {

struct IndependentCertificate {
  bool stable = false;
  double max_pole = 0.0;   // max Re λ (continuous) or max |λ| − 1 (discrete)
  double norm = 0.0;       // norms::hinf_norm
  double grid_peak = 0.0;  // max σ̄ over a log grid and the poles' frequencies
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
  c.norm = norms::hinf_norm(T, o).norm;
  const double wmax = T.is_discrete() ? M_PI / T.Ts() : 1e5;
  for (int i = 0; i <= 400; ++i) {
    const double w = T.is_discrete() ? wmax * i / 400.0 : 1e-4 * std::pow(wmax / 1e-4, i / 400.0);
    c.grid_peak = std::max(c.grid_peak, norms::sigma_max_at(T, w));
  }
  return c;
}

inline std::string data_dir(const std::string& sub) {
  return std::string(MAGLEV_TEST_DATA) + "/" + sub;
}

}  // namespace maglev::synthesis::test
