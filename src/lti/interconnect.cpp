#include "lti/interconnect.h"

#include <cmath>
#include <limits>
#include <string>

#include "core/checks.h"
#include "core/number_text.h"

namespace maglev::lti {

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

void demand_same_domain(const StateSpace& G1, const StateSpace& G2, std::string_view where) {
  demand(G1.Ts() == G2.Ts(), where,
         "systems have different time domains (Ts " + fixed_text(G1.Ts(), 6) + " and " +
             fixed_text(G2.Ts(), 6) + ")");
}

Matrix block_diagonal(const Matrix& X, const Matrix& Y) {
  Matrix Z = Matrix::Zero(X.rows() + Y.rows(), X.cols() + Y.cols());
  Z.topLeftCorner(X.rows(), X.cols()) = X;
  Z.bottomRightCorner(Y.rows(), Y.cols()) = Y;
  return Z;
}

Matrix vstack(const Matrix& X, const Matrix& Y) {
  Matrix Z(X.rows() + Y.rows(), X.cols());
  Z << X, Y;
  return Z;
}

Matrix hstack(const Matrix& X, const Matrix& Y) {
  Matrix Z(X.rows(), X.cols() + Y.cols());
  Z << X, Y;
  return Z;
}

// The LU of a square matrix that an interconnection must invert; InvalidInput when it is
// singular to working precision: σ_min ≤ k·ε·max(1, σ_max).
Eigen::PartialPivLU<Matrix> invertible_or_throw(const Matrix& M, std::string_view where,
                                                std::string_view what) {
  if (M.rows() > 0) {
    Eigen::JacobiSVD<Matrix> svd(M);
    const Vector& s = svd.singularValues();
    const double smax = s(0), smin = s(s.size() - 1);
    demand(smin > static_cast<double>(M.rows()) * kEps * std::max(1.0, smax), where,
           std::string(what));
  }
  return Eigen::PartialPivLU<Matrix>(M);
}

// lu.solve(rhs), but an empty right-hand side gives an empty result: Eigen's triangular solve
// binds a reference through the null data pointer of a 0-column matrix (undefined behaviour that
// UBSan reports), e.g. for the C matrices of a static plant and a static controller.
Matrix solve_lu(const Eigen::PartialPivLU<Matrix>& lu, const Matrix& rhs) {
  if (rhs.rows() == 0 || rhs.cols() == 0) return Matrix::Zero(rhs.rows(), rhs.cols());
  return lu.solve(rhs);
}

}  // namespace

StateSpace series(const StateSpace& G1, const StateSpace& G2) {
  constexpr std::string_view where = "series";
  demand_same_domain(G1, G2, where);
  demand(G1.ny() == G2.nu(), where,
         "G1 has " + std::to_string(G1.ny()) + " outputs, G2 has " + std::to_string(G2.nu()) +
             " inputs");
  const Eigen::Index n1 = G1.nx(), n2 = G2.nx();
  Matrix A = Matrix::Zero(n1 + n2, n1 + n2);
  A.topLeftCorner(n1, n1) = G1.A();
  A.bottomLeftCorner(n2, n1) = G2.B() * G1.C();
  A.bottomRightCorner(n2, n2) = G2.A();
  Matrix B = vstack(G1.B(), G2.B() * G1.D());
  Matrix C = hstack(G2.D() * G1.C(), G2.C());
  Matrix D = G2.D() * G1.D();
  return StateSpace(std::move(A), std::move(B), std::move(C), std::move(D), G1.Ts());
}

StateSpace parallel(const StateSpace& G1, const StateSpace& G2) {
  constexpr std::string_view where = "parallel";
  demand_same_domain(G1, G2, where);
  demand(G1.nu() == G2.nu() && G1.ny() == G2.ny(), where,
         "systems are " + shape_string(G1.ny(), G1.nu()) + " and " +
             shape_string(G2.ny(), G2.nu()) + " (outputs x inputs)");
  return StateSpace(block_diagonal(G1.A(), G2.A()), vstack(G1.B(), G2.B()), hstack(G1.C(), G2.C()),
                    G1.D() + G2.D(), G1.Ts());
}

StateSpace feedback(const StateSpace& G, const StateSpace& H, FeedbackSign sign) {
  constexpr std::string_view where = "feedback";
  demand_same_domain(G, H, where);
  demand(H.nu() == G.ny() && H.ny() == G.nu(), where,
         "G is " + shape_string(G.ny(), G.nu()) + ", H must be " + shape_string(G.nu(), G.ny()) +
             " (outputs x inputs), is " + shape_string(H.ny(), H.nu()));
  const double s = static_cast<double>(static_cast<int>(sign));
  const Eigen::Index p = G.ny(), m = G.nu(), n1 = G.nx();
  // y = E (C1 x1 + σ D1 C2 x2 + D1 u), E = (I − σ D1 D2)⁻¹;  e = u + σ (C2 x2 + D2 y)
  const auto lu = invertible_or_throw(Matrix::Identity(p, p) - s * G.D() * H.D(), where,
                                      "not well-posed: I - sign*DG*DH is singular");
  const Matrix Cy = solve_lu(lu, hstack(G.C(), s * G.D() * H.C()));
  const Matrix Dy = solve_lu(lu, G.D());
  const Matrix Ce = hstack(Matrix::Zero(m, n1), s * H.C()) + s * H.D() * Cy;
  const Matrix De = Matrix::Identity(m, m) + s * H.D() * Dy;
  Matrix A = block_diagonal(G.A(), H.A()) + vstack(G.B() * Ce, H.B() * Cy);
  Matrix B = vstack(G.B() * De, H.B() * Dy);
  return StateSpace(std::move(A), std::move(B), Cy, Dy, G.Ts());
}

StateSpace feedback(const StateSpace& G, FeedbackSign sign) {
  demand(G.nu() == G.ny(), "feedback",
         "unity feedback needs a square system, G is " + shape_string(G.ny(), G.nu()));
  return feedback(G, StateSpace::gain(Matrix::Identity(G.ny(), G.ny()), G.Ts()), sign);
}

StateSpace append(const StateSpace& G1, const StateSpace& G2) {
  demand_same_domain(G1, G2, "append");
  return StateSpace(block_diagonal(G1.A(), G2.A()), block_diagonal(G1.B(), G2.B()),
                    block_diagonal(G1.C(), G2.C()), block_diagonal(G1.D(), G2.D()), G1.Ts());
}

StateSpace stack_outputs(const StateSpace& G1, const StateSpace& G2) {
  constexpr std::string_view where = "stack_outputs";
  demand_same_domain(G1, G2, where);
  demand(G1.nu() == G2.nu(), where,
         "systems have " + std::to_string(G1.nu()) + " and " + std::to_string(G2.nu()) + " inputs");
  return StateSpace(block_diagonal(G1.A(), G2.A()), vstack(G1.B(), G2.B()),
                    block_diagonal(G1.C(), G2.C()), vstack(G1.D(), G2.D()), G1.Ts());
}

StateSpace stack_inputs(const StateSpace& G1, const StateSpace& G2) {
  constexpr std::string_view where = "stack_inputs";
  demand_same_domain(G1, G2, where);
  demand(
      G1.ny() == G2.ny(), where,
      "systems have " + std::to_string(G1.ny()) + " and " + std::to_string(G2.ny()) + " outputs");
  return StateSpace(block_diagonal(G1.A(), G2.A()), block_diagonal(G1.B(), G2.B()),
                    hstack(G1.C(), G2.C()), hstack(G1.D(), G2.D()), G1.Ts());
}

StateSpace select(const StateSpace& G, const std::vector<Eigen::Index>& outputs,
                  const std::vector<Eigen::Index>& inputs) {
  constexpr std::string_view where = "select";
  for (auto i : outputs)
    demand(i >= 0 && i < G.ny(), where, "output index " + std::to_string(i) + " out of range");
  for (auto j : inputs)
    demand(j >= 0 && j < G.nu(), where, "input index " + std::to_string(j) + " out of range");
  const auto p = static_cast<Eigen::Index>(outputs.size());
  const auto m = static_cast<Eigen::Index>(inputs.size());
  Matrix B(G.nx(), m), C(p, G.nx()), D(p, m);
  for (Eigen::Index j = 0; j < m; ++j) B.col(j) = G.B().col(inputs[static_cast<std::size_t>(j)]);
  for (Eigen::Index i = 0; i < p; ++i) {
    C.row(i) = G.C().row(outputs[static_cast<std::size_t>(i)]);
    for (Eigen::Index j = 0; j < m; ++j)
      D(i, j) = G.D()(outputs[static_cast<std::size_t>(i)], inputs[static_cast<std::size_t>(j)]);
  }
  return StateSpace(G.A(), std::move(B), std::move(C), std::move(D), G.Ts());
}

StateSpace lft(const StateSpace& P, const StateSpace& K, Eigen::Index nmeas, Eigen::Index ncon) {
  constexpr std::string_view where = "lft";
  demand_same_domain(P, K, where);
  demand(nmeas >= 0 && nmeas <= P.ny(), where,
         "nmeas = " + std::to_string(nmeas) + " but P has " + std::to_string(P.ny()) + " outputs");
  demand(ncon >= 0 && ncon <= P.nu(), where,
         "ncon = " + std::to_string(ncon) + " but P has " + std::to_string(P.nu()) + " inputs");
  demand(K.nu() == nmeas && K.ny() == ncon, where,
         "K must be " + shape_string(ncon, nmeas) +
             " (outputs x inputs) for nmeas = " + std::to_string(nmeas) +
             ", ncon = " + std::to_string(ncon) + ", is " + shape_string(K.ny(), K.nu()));
  const Eigen::Index n = P.nx(), nk = K.nx();
  const Eigen::Index nw = P.nu() - ncon, nz = P.ny() - nmeas;
  const Matrix B1 = P.B().leftCols(nw), B2 = P.B().rightCols(ncon);
  const Matrix C1 = P.C().topRows(nz), C2 = P.C().bottomRows(nmeas);
  const Matrix D11 = P.D().topLeftCorner(nz, nw), D12 = P.D().topRightCorner(nz, ncon);
  const Matrix D21 = P.D().bottomLeftCorner(nmeas, nw), D22 = P.D().bottomRightCorner(nmeas, ncon);
  // eq. 13 in state space: Δ = I − D22 D_K; y = Δ⁻¹ (C2 x_P + D22 C_K x_K + D21 w)
  const auto lu = invertible_or_throw(Matrix::Identity(nmeas, nmeas) - D22 * K.D(), where,
                                      "not well-posed: I - D22*DK is singular");
  const Matrix Cy = solve_lu(lu, hstack(C2, D22 * K.C()));
  const Matrix Dy = solve_lu(lu, D21);
  // u = C_K x_K + D_K y
  const Matrix Cu = hstack(Matrix::Zero(ncon, n), K.C()) + K.D() * Cy;
  const Matrix Du = K.D() * Dy;
  Matrix A = block_diagonal(P.A(), K.A()) + vstack(B2 * Cu, K.B() * Cy);
  Matrix B = vstack(B1 + B2 * Du, K.B() * Dy);
  Matrix C = hstack(C1, Matrix::Zero(nz, nk)) + D12 * Cu;
  Matrix D = D11 + D12 * Du;
  return StateSpace(std::move(A), std::move(B), std::move(C), std::move(D), P.Ts());
}

}  // namespace maglev::lti
