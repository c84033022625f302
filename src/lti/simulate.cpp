#include "lti/simulate.h"

#include <cmath>
#include <string>

#include "core/checks.h"
#include "core/number_text.h"
#include "lti/discretize.h"
#include "lti/signal_csv.h"

namespace maglev::lti {

InputHold input_hold_from_string(std::string_view name) {
  if (name == "zoh") return InputHold::kZoh;
  if (name == "foh") return InputHold::kFoh;
  throw InvalidInput("unknown input hold \"" + std::string(name) + "\" (zoh or foh)");
}

Eigen::Index first_nonuniform_sample(const Vector& t) {
  const Eigen::Index N = t.size();
  if (N < 2) return -1;
  // against the first step, so that the index names the row where the irregularity is
  const double dt = t(1) - t(0);
  for (Eigen::Index k = 1; k < N; ++k) {
    const double step = t(k) - t(k - 1);
    if (!(step > 0.0) || !(dt > 0.0) || !(std::abs(step - dt) <= kUniformTolerance * dt)) return k;
  }
  return -1;
}

SimulationResult lsim(const StateSpace& sys, const Vector& t, const Matrix& U, const Vector& x0,
                      InputHold hold) {
  constexpr std::string_view where = "lsim";
  const Eigen::Index N = t.size(), n = sys.nx(), m = sys.nu(), p = sys.ny();
  demand(N >= 1, where, "need at least one time sample");
  demand(U.rows() == N && U.cols() == m, where,
         "input is " + shape_string(U.rows(), U.cols()) + ", expected " + shape_string(N, m) +
             " (samples x inputs)");
  demand(t.allFinite(), where, "t must be finite");
  demand_finite(U, where, "U");
  demand(x0.size() == 0 || x0.size() == n, where,
         "x0 has " + std::to_string(x0.size()) + " entries, the system has " + std::to_string(n) +
             " states");
  demand(x0.allFinite(), where, "x0 must be finite");
  demand(!(sys.is_discrete() && hold == InputHold::kFoh), where,
         "foh applies to continuous systems only (a discrete system has no inter-sample input)");
  double dt = 0.0;
  if (N > 1) {
    dt = (t(N - 1) - t(0)) / static_cast<double>(N - 1);
    const Eigen::Index k = first_nonuniform_sample(t);
    demand(
        k < 0, where,
        "t is not strictly increasing and uniform at sample " + std::to_string(k) + " (0-based)");
    if (sys.is_discrete())
      demand(std::abs(dt - sys.Ts()) <= kUniformTolerance * sys.Ts(), where,
             "the time step " + shortest_text(dt) + " differs from the system's Ts " +
                 shortest_text(sys.Ts()));
  }
  SimulationResult r{t, Matrix(N, p), Matrix(N, n)};
  Vector x = x0.size() == n ? x0 : Vector::Zero(n);
  Matrix Phi, G0, G1;  // x_{k+1} = Φ x_k + G0 u_k + G1 u_{k+1}
  if (N > 1 && n > 0) {
    if (sys.is_discrete()) {
      Phi = sys.A();
      G0 = sys.B();
    } else {
      const HoldMatrices h = hold_matrices(sys.A(), sys.B(), dt, hold == InputHold::kFoh);
      Phi = h.Phi;
      if (hold == InputHold::kFoh) {
        G0 = h.Gamma1 - h.Gamma2;
        G1 = h.Gamma2;
      } else {
        G0 = h.Gamma1;
      }
    }
  }
  const Matrix Ct = sys.C().transpose(), Dt = sys.D().transpose();
  Vector xn(n);
  for (Eigen::Index k = 0; k < N; ++k) {
    r.x.row(k) = x.transpose();
    r.y.row(k).noalias() = x.transpose() * Ct + U.row(k) * Dt;
    if (k + 1 < N && n > 0) {
      xn.noalias() = Phi * x + G0 * U.row(k).transpose();
      if (G1.size()) xn.noalias() += G1 * U.row(k + 1).transpose();
      x.swap(xn);
    }
  }
  return r;
}

}  // namespace maglev::lti
