#include "synthesis/augment.h"

#include <cmath>
#include <string>

#include "core/checks.h"
#include "core/number_text.h"

namespace maglev::synthesis {
namespace {

using lti::StateSpace;

// W·I_k: k copies of a SISO weight on the diagonal (Kronecker product with I_k).
StateSpace replicate(const StateSpace& W, Eigen::Index k) {
  const auto n = W.nx();
  Matrix A = Matrix::Zero(n * k, n * k), B = Matrix::Zero(n * k, k), C = Matrix::Zero(k, n * k),
         D = Matrix::Zero(k, k);
  for (Eigen::Index i = 0; i < k; ++i) {
    A.block(i * n, i * n, n, n) = W.A();
    B.block(i * n, i, n, 1) = W.B();
    C.block(i, i * n, 1, n) = W.C();
    D(i, i) = W.D()(0, 0);
  }
  return StateSpace(A, B, C, D, W.Ts());
}

// The weight as it acts on a signal of `width` channels, or nullopt.
std::optional<StateSpace> fit_weight(const std::optional<StateSpace>& W, Eigen::Index width,
                                     double Ts, const char* name, const char* signal) {
  if (!W) return std::nullopt;
  demand(W->Ts() == Ts, "augw",
         std::string(name) + " has Ts = " + fixed_text(W->Ts(), 6) +
             ", G has Ts = " + fixed_text(Ts, 6));
  demand(W->ny() > 0, "augw", std::string(name) + " has no outputs (omit it instead)");
  if (W->nu() == 1 && W->ny() == 1 && width != 1) return replicate(*W, width);
  demand(W->nu() == width, "augw",
         std::string(name) + " has " + std::to_string(W->nu()) + " inputs, " + signal + " has " +
             std::to_string(width) + " channels (a SISO weight is applied to each)");
  return W;
}

StateSpace empty_weight(Eigen::Index inputs, double Ts) {
  return StateSpace(Matrix(0, 0), Matrix(0, inputs), Matrix(0, 0), Matrix(0, inputs), Ts);
}

}  // namespace

AugmentedPlant augw(const StateSpace& G, const std::optional<StateSpace>& W1_in,
                    const std::optional<StateSpace>& W2_in,
                    const std::optional<StateSpace>& W3_in) {
  const double Ts = G.Ts();
  const auto p = G.ny(), m = G.nu();
  demand(p > 0 && m > 0, "augw", "G must have inputs and outputs");
  demand(W1_in || W2_in || W3_in, "augw", "every weight is empty: no performance output");
  const StateSpace W1 = fit_weight(W1_in, p, Ts, "W1", "the error e").value_or(empty_weight(p, Ts));
  const StateSpace W2 =
      fit_weight(W2_in, m, Ts, "W2", "the control u").value_or(empty_weight(m, Ts));
  const StateSpace W3 =
      fit_weight(W3_in, p, Ts, "W3", "the output y").value_or(empty_weight(p, Ts));

  const auto ng = G.nx(), n1 = W1.nx(), n2 = W2.nx(), n3 = W3.nx();
  const auto q1 = W1.ny(), q2 = W2.ny(), q3 = W3.ny();
  const auto n = ng + n1 + n2 + n3, nz = q1 + q2 + q3;
  const Eigen::Index o1 = ng, o2 = ng + n1, o3 = ng + n1 + n2;  // state offsets

  Matrix A = Matrix::Zero(n, n), B = Matrix::Zero(n, p + m), C = Matrix::Zero(nz + p, n),
         D = Matrix::Zero(nz + p, p + m);
  const Matrix& Cg = G.C();
  const Matrix& Dg = G.D();
  // ẋ_G = A_G x_G + B_G u
  A.block(0, 0, ng, ng) = G.A();
  B.block(0, p, ng, m) = G.B();
  // ẋ_1 = A_1 x_1 + B_1 e,  e = w − C_G x_G − D_G u
  A.block(o1, 0, n1, ng) = -W1.B() * Cg;
  A.block(o1, o1, n1, n1) = W1.A();
  B.block(o1, 0, n1, p) = W1.B();
  B.block(o1, p, n1, m) = -W1.B() * Dg;
  // ẋ_2 = A_2 x_2 + B_2 u
  A.block(o2, o2, n2, n2) = W2.A();
  B.block(o2, p, n2, m) = W2.B();
  // ẋ_3 = A_3 x_3 + B_3 (C_G x_G + D_G u)
  A.block(o3, 0, n3, ng) = W3.B() * Cg;
  A.block(o3, o3, n3, n3) = W3.A();
  B.block(o3, p, n3, m) = W3.B() * Dg;
  // z1 = C_1 x_1 + D_1 e
  C.block(0, 0, q1, ng) = -W1.D() * Cg;
  C.block(0, o1, q1, n1) = W1.C();
  D.block(0, 0, q1, p) = W1.D();
  D.block(0, p, q1, m) = -W1.D() * Dg;
  // z2 = C_2 x_2 + D_2 u
  C.block(q1, o2, q2, n2) = W2.C();
  D.block(q1, p, q2, m) = W2.D();
  // z3 = C_3 x_3 + D_3 (C_G x_G + D_G u)
  C.block(q1 + q2, 0, q3, ng) = W3.D() * Cg;
  C.block(q1 + q2, o3, q3, n3) = W3.C();
  D.block(q1 + q2, p, q3, m) = W3.D() * Dg;
  // y = e = w − C_G x_G − D_G u
  C.block(nz, 0, p, ng) = -Cg;
  D.block(nz, 0, p, p) = Matrix::Identity(p, p);
  D.block(nz, p, p, m) = -Dg;

  AugmentedPlant r{StateSpace(A, B, C, D, Ts), p, m, q1, q2, q3};
  return r;
}

GeneralizedPlant to_generalized_plant(const AugmentedPlant& plant) {
  return GeneralizedPlant(plant.P, plant.nmeas, plant.ncon);
}

StateSpace makeweight(double dcgain, double freq, double hfgain, double mag) {
  constexpr std::string_view where = "makeweight";
  demand(std::isfinite(dcgain) && dcgain > 0.0, where, "dcgain must be a finite number > 0");
  demand(std::isfinite(hfgain) && hfgain > 0.0, where, "hfgain must be a finite number > 0");
  demand(std::isfinite(mag) && mag > 0.0, where, "mag must be a finite number > 0");
  demand(std::isfinite(freq) && freq > 0.0, where, "freq must be a finite number > 0");
  demand((dcgain < mag && mag < hfgain) || (dcgain > mag && mag > hfgain), where,
         "need dcgain < mag < hfgain or dcgain > mag > hfgain");
  // |W(jω)|² = (h²ω² + d²a²)/(ω² + a²) = mag² at ω = freq.
  const double a = freq * std::sqrt((mag * mag - hfgain * hfgain) / (dcgain * dcgain - mag * mag));
  const double bc = a * (dcgain - hfgain);  // W = h + a(d − h)/(s + a)
  const double b = std::sqrt(std::abs(bc));
  return StateSpace(Matrix::Constant(1, 1, -a), Matrix::Constant(1, 1, b),
                    Matrix::Constant(1, 1, bc < 0 ? -b : b), Matrix::Constant(1, 1, hfgain));
}

}  // namespace maglev::synthesis
