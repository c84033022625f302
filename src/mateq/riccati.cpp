#include "mateq/riccati.h"

#include <cmath>
#include <cstdio>
#include <vector>

#include "core/checks.h"
#include "mateq/lapack.h"
#include "mateq/lyapunov.h"
#include "mateq/schur.h"

namespace maglev::mateq {

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

double norm1(const Eigen::Ref<const Matrix>& M) {
  return M.size() == 0 ? 0.0 : M.cwiseAbs().colwise().sum().maxCoeff();
}

std::string format_double(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}

struct Problem {
  Matrix A, B, Q, R, S;
};

void demand_symmetric(const Matrix& M, const char* where, const char* name) {
  const double n = M.norm();
  const double asym = (M - M.transpose()).norm();
  demand(asym <= kSymmetryTolerance * n, where,
         std::string(name) + " is not symmetric (‖" + name + " − " + name + "ᵀ‖/‖" + name +
             "‖ = " + format_double(n > 0 ? asym / n : 0.0) + ")");
}

Problem validated(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B,
                  const Eigen::Ref<const Matrix>& Q, const Eigen::Ref<const Matrix>& R,
                  const Eigen::Ref<const Matrix>& S, const char* where) {
  demand_square(A, where, "A");
  const Eigen::Index n = A.rows();
  demand(B.rows() == n, where,
         "B must have n = " + std::to_string(n) + " rows, got " + shape_string(B.rows(), B.cols()));
  const Eigen::Index m = B.cols();
  demand_shape(Q, n, n, where, "Q");
  demand_shape(R, m, m, where, "R");
  if (S.size() != 0 || S.rows() != 0) demand_shape(S, n, m, where, "S");
  demand_finite(A, where, "A");
  demand_finite(B, where, "B");
  demand_finite(Q, where, "Q");
  demand_finite(R, where, "R");
  demand_finite(S, where, "S");
  Problem p{A, B, Q, R, S.size() == 0 ? Matrix::Zero(n, m) : Matrix(S)};
  demand_symmetric(p.Q, where, "Q");
  demand_symmetric(p.R, where, "R");
  p.Q = 0.5 * (p.Q + p.Q.transpose());
  p.R = 0.5 * (p.R + p.R.transpose());
  if (m == 0) {
    // No input: the same equation with one input of zero effect (B = 0, R = 1, S = 0); the
    // caller drops the gain's row again.
    p.B = Matrix::Zero(n, 1);
    p.R = Matrix::Identity(1, 1);
    p.S = Matrix::Zero(n, 1);
  }
  return p;
}

// σ balancing ‖Q/σ‖₁ against ‖σ·G‖₁ (G = B R⁻¹ Bᵀ or its estimate ‖B‖₁²/‖R‖₁).
double cost_scaling(double qnorm, double gnorm) {
  if (!(qnorm > 0.0) || !(gnorm > 0.0) || !std::isfinite(qnorm) || !std::isfinite(gnorm))
    return 1.0;
  const double s = std::sqrt(qnorm / gnorm);
  return std::isfinite(s) && s > 0.0 ? s : 1.0;
}

void copy_subspace_outcome(const SubspaceSolution& sub, Eigen::Index n, RiccatiResult& r) {
  r.status = sub.status;
  r.message = sub.message;
  r.cond_u11 = sub.cond_u11;
  r.stability_margin = sub.stability_margin;
  if (sub.eigenvalues.size() >= n) r.closed_loop_poles = sub.eigenvalues.head(n);
}

// ‖Ω⁻¹‖₁ for the closed-loop Lyapunov (continuous) or Stein (discrete) operator
// Ω(Z) = A_cᵀZ + ZA_c resp. A_cᵀZA_c − Z, by Hager–Higham (dlacn2) on vec(Z).
double inverse_operator_norm1(const Matrix& Ac, bool discrete) {
  const Eigen::Index n = Ac.rows();
  const OrderedSchur s = ordered_schur(Ac, [](Complex) { return false; });
  if (s.status != Status::kSolved) return std::numeric_limits<double>::infinity();
  const int nn = static_cast<int>(n * n);
  Vector v(nn), x(nn);
  std::vector<int> isgn(static_cast<std::size_t>(nn));
  double est = 0.0;
  int kase = 0, isave[3] = {0, 0, 0};
  Matrix C(n, n);
  for (int iter = 0; iter < 20; ++iter) {
    lapack::dlacn2_(&nn, v.data(), x.data(), isgn.data(), &est, &kase, isave);
    if (kase == 0) break;
    // kase 1: x := Ω⁻¹x (Tᵀ-form on the Schur basis); kase 2: x := Ω⁻ᵀx.
    C = Eigen::Map<Matrix>(x.data(), n, n);
    C = s.U.transpose() * C * s.U;
    const bool transpose = kase == 1;
    const bool ok = discrete ? detail::solve_schur_discrete(s.T, C, transpose)
                             : detail::solve_schur_continuous(s.T, C, transpose);
    if (!ok) return std::numeric_limits<double>::infinity();
    Eigen::Map<Matrix>(x.data(), n, n) = s.U * C * s.U.transpose();
  }
  return est;
}

// The (2n+m)×(2n+m) extended pencil compressed to 2n×2n: with the QL factorisation
// [B; −S; R] = W·[0; Lw], the first 2n rows of Wᵀ·[L M] have zero last m columns.
struct CompressedPencil {
  Matrix L, M;        // 2n×2n
  Matrix Lb, Mb, Lw;  // the last m rows (for the gain): [Lb Lw] and [Mb 0]
};

CompressedPencil compress_extended_pencil(const Problem& p, double sigma, bool discrete) {
  const Eigen::Index n = p.A.rows(), m = p.B.cols(), N = 2 * n + m;
  Matrix L = Matrix::Zero(N, 2 * n), M = Matrix::Zero(N, 2 * n), W(N, m);
  L.block(0, 0, n, n) = p.A;
  L.block(n, 0, n, n) = -p.Q / sigma;
  L.block(2 * n, 0, m, n) = p.S.transpose() / sigma;
  M.block(0, 0, n, n).setIdentity();
  if (discrete) {
    // A x + B u = λx;  −Q x + p − S u = λAᵀp;  Sᵀx + R u = −λBᵀp   (p_{k+1} = λ p_k)
    L.block(n, n, n, n).setIdentity();
    M.block(n, n, n, n) = p.A.transpose();
    M.block(2 * n, n, m, n) = -p.B.transpose();
  } else {
    // A x + B u = λx;  −Q x − Aᵀp − S u = λp;  Sᵀx + Bᵀp + R u = 0
    L.block(n, n, n, n) = -p.A.transpose();
    L.block(2 * n, n, m, n) = p.B.transpose();
    M.block(n, n, n, n).setIdentity();
  }
  W.topRows(n) = p.B;
  W.middleRows(n, n) = -p.S / sigma;
  W.bottomRows(m) = p.R / sigma;
  CompressedPencil c;
  if (m > 0) {
    const int rows = static_cast<int>(N), cols = static_cast<int>(m), k = cols,
              c2 = static_cast<int>(2 * n);
    std::vector<double> tau(static_cast<std::size_t>(m));
    int info = 0, lwork = -1;
    double wq = 0;
    lapack::dgeqlf_(&rows, &cols, W.data(), &rows, tau.data(), &wq, &lwork, &info);
    lwork = std::max({1, static_cast<int>(wq), 64 * std::max(c2, cols)});
    std::vector<double> work(static_cast<std::size_t>(lwork));
    lapack::dgeqlf_(&rows, &cols, W.data(), &rows, tau.data(), work.data(), &lwork, &info);
    lapack::dormql_("L", "T", &rows, &c2, &k, W.data(), &rows, tau.data(), L.data(), &rows,
                    work.data(), &lwork, &info, 1, 1);
    lapack::dormql_("L", "T", &rows, &c2, &k, W.data(), &rows, tau.data(), M.data(), &rows,
                    work.data(), &lwork, &info, 1, 1);
    c.Lw = W.bottomRows(m).triangularView<Eigen::Lower>();
  }
  c.L = L.topRows(2 * n);
  c.M = M.topRows(2 * n);
  c.Lb = L.bottomRows(m);
  c.Mb = M.bottomRows(m);
  return c;
}

void finish(const Problem& p, bool discrete, const RiccatiOptions& options, RiccatiResult& r) {
  const Eigen::Index n = p.A.rows();
  Matrix N;  // XB + S (CARE) or AᵀXB + S (DARE)
  Matrix res;
  double den = 0.0;
  const Matrix AtX = p.A.transpose() * r.X;
  if (discrete) {
    N = AtX * p.B + p.S;
    const Matrix AtXA = AtX * p.A;
    const Matrix NK = N * r.K;
    res = AtXA - r.X - NK + p.Q;
    den = p.Q.norm() + AtXA.norm() + r.X.norm() + NK.norm();
  } else {
    N = r.X * p.B + p.S;
    const Matrix NK = N * r.K;
    res = AtX + AtX.transpose() - NK + p.Q;
    den = p.Q.norm() + 2 * AtX.norm() + NK.norm();
  }
  r.relative_residual = den > 0.0 ? res.norm() / den : res.norm();
  if (options.estimate_condition && n > 0) {
    const double xn = norm1(r.X);
    if (xn > 0.0) {
      const Matrix Ac = p.A - p.B * r.K;
      const double inv = inverse_operator_norm1(Ac, discrete);
      const double an = norm1(p.A);
      const double num = norm1(p.Q) + an * xn * (discrete ? an : 2.0) + norm1(N) * norm1(r.K);
      r.condition_estimate = inv * num / xn;
    }
  }
  if (!std::isfinite(r.relative_residual)) {
    r.status = Status::kNumericalFailure;
    r.message = "the residual is not finite";
  } else if (r.relative_residual > options.residual_tolerance) {
    r.status = Status::kSolvedInaccurately;
    r.message = "relative residual " + format_double(r.relative_residual) + " above " +
                format_double(options.residual_tolerance) +
                (std::isfinite(r.condition_estimate)
                     ? " (condition estimate " + format_double(r.condition_estimate) + ")"
                     : std::string());
  } else {
    r.status = Status::kSolved;
  }
}

// CARE by the Hamiltonian of the equivalent equation without cross term:
// Ã = A − B R⁻¹Sᵀ, G = B R⁻¹Bᵀ, Q̃ = Q − S R⁻¹Sᵀ; H = [Ã, −σG; −Q̃/σ, −Ãᵀ], X = σ·X̃.
void care_hamiltonian(const Problem& p, const Eigen::PartialPivLU<Matrix>& rlu,
                      const RiccatiOptions& options, RiccatiResult& r) {
  const Eigen::Index n = p.A.rows();
  const Matrix RiBt = rlu.solve(p.B.transpose());  // R⁻¹Bᵀ
  const Matrix RiSt = rlu.solve(p.S.transpose());  // R⁻¹Sᵀ
  Matrix G = p.B * RiBt;
  G = 0.5 * (G + G.transpose());
  Matrix Qt = p.Q - p.S * RiSt;
  Qt = 0.5 * (Qt + Qt.transpose());
  const Matrix At = p.A - p.B * RiSt;
  const double sigma = options.scale ? cost_scaling(norm1(Qt), norm1(G)) : 1.0;
  Matrix H(2 * n, 2 * n);
  H << At, -sigma * G, -Qt / sigma, -At.transpose();
  const SubspaceSolution sub = riccati_from_hamiltonian(H, options.subspace);
  r.scaling_factor = sigma;
  r.method_used = RiccatiMethod::kHamiltonian;
  copy_subspace_outcome(sub, n, r);
  if (sub.status != Status::kSolved) return;
  r.X = sigma * sub.X;
  r.K = rlu.solve(p.B.transpose() * r.X + p.S.transpose());
  finish(p, false, options, r);
}

// CARE or DARE by ordered QZ of the compressed extended pencil.
void extended_pencil(const Problem& p, bool discrete, const RiccatiOptions& options,
                     RiccatiResult& r) {
  const Eigen::Index n = p.A.rows(), m = p.B.cols();
  const double bn = norm1(p.B);
  const double sigma =
      options.scale && norm1(p.R) > 0.0 ? cost_scaling(norm1(p.Q), bn * bn / norm1(p.R)) : 1.0;
  const CompressedPencil c = compress_extended_pencil(p, sigma, discrete);
  const double wnorm = bn + norm1(p.S) / sigma + norm1(p.R) / sigma;
  if (m > 0 && !(c.Lw.diagonal().cwiseAbs().minCoeff() > kEps * static_cast<double>(m) * wnorm)) {
    r.status = Status::kAssumptionViolated;
    r.message =
        "[B; S; R] does not have full column rank: the extended pencil is singular "
        "(an input that enters neither the dynamics nor the cost)";
    return;
  }
  const TimeDomain domain = discrete ? TimeDomain::kDiscrete : TimeDomain::kContinuous;
  OrderedQZ qz;
  const SubspaceSolution sub = riccati_from_pencil(c.L, c.M, domain, options.subspace, &qz);
  r.scaling_factor = sigma;
  r.method_used = RiccatiMethod::kExtendedPencil;
  copy_subspace_outcome(sub, n, r);
  if (sub.status != Status::kSolved) return;
  r.X = sigma * sub.X;
  if (discrete) {
    // K = (R + BᵀXB)⁻¹(BᵀXA + Sᵀ); R + BᵀXB may be indefinite (H∞) but must be invertible.
    const Matrix XB = r.X * p.B;
    const Matrix Rb = p.R + p.B.transpose() * XB;
    Eigen::PartialPivLU<Matrix> lu(Rb);
    if (m > 0 && !(lu.rcond() > kEps)) {
      r.status = Status::kNumericalFailure;
      r.message = "R + BᵀXB is singular (rcond " + format_double(lu.rcond()) + ")";
      return;
    }
    r.K = m > 0 ? Matrix(lu.solve(XB.transpose() * p.A + p.S.transpose())) : Matrix(0, n);
  } else if (m > 0) {
    // The input part of the deflating subspace: L·[Z1; U3] = M·[Z1; 0]·Λ, Λ = T11⁻¹S11, whose
    // last m rows give Lw·U3 = Mb·Z1·Λ − Lb·Z1, and u = −Kx: K = −U3·Z11⁻¹. Never forms R⁻¹,
    // so it holds for singular R.
    const Matrix Z1 = qz.Z.leftCols(n);
    const Matrix Lambda =
        qz.T.topLeftCorner(n, n).triangularView<Eigen::Upper>().solve(qz.S.topLeftCorner(n, n));
    Matrix U3 = c.Mb * Z1 * Lambda - c.Lb * Z1;
    c.Lw.triangularView<Eigen::Lower>().solveInPlace(U3);
    const Matrix Z11 = Z1.topRows(n);
    r.K = -Z11.transpose().partialPivLu().solve(U3.transpose()).transpose();
  } else {
    r.K = Matrix(0, n);
  }
  finish(p, discrete, options, r);
}

}  // namespace

RiccatiResult solve_care(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B,
                         const Eigen::Ref<const Matrix>& Q, const Eigen::Ref<const Matrix>& R,
                         const Eigen::Ref<const Matrix>& S, const RiccatiOptions& options) {
  const Problem p = validated(A, B, Q, R, S, "solve_care");
  RiccatiResult r;
  const Eigen::Index n = p.A.rows(), m = p.B.cols();
  if (n == 0) {
    r.X = Matrix(0, 0);
    r.K = Matrix(B.cols(), 0);
    r.status = Status::kSolved;
    r.relative_residual = 0.0;
    return r;
  }
  Eigen::PartialPivLU<Matrix> rlu;
  double rcond_r = 1.0;
  if (m > 0) {
    rlu.compute(p.R);
    rcond_r = rlu.rcond();
  }
  RiccatiMethod method = options.method;
  if (method == RiccatiMethod::kAuto)
    method = rcond_r >= options.hamiltonian_min_rcond_r ? RiccatiMethod::kHamiltonian
                                                        : RiccatiMethod::kExtendedPencil;
  if (method == RiccatiMethod::kHamiltonian) {
    if (m > 0 && !(rcond_r > kEps)) {
      r.status = Status::kNumericalFailure;
      r.message = "R is singular (rcond " + format_double(rcond_r) +
                  "): the Hamiltonian method needs R⁻¹; use the extended pencil";
      return r;
    }
    care_hamiltonian(p, rlu, options, r);
  } else {
    extended_pencil(p, false, options, r);
  }
  if (B.cols() == 0 && r.K.size() > 0) r.K = Matrix(0, n);
  return r;
}

RiccatiResult solve_dare(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B,
                         const Eigen::Ref<const Matrix>& Q, const Eigen::Ref<const Matrix>& R,
                         const Eigen::Ref<const Matrix>& S, const RiccatiOptions& options) {
  const Problem p = validated(A, B, Q, R, S, "solve_dare");
  RiccatiResult r;
  demand(options.method != RiccatiMethod::kHamiltonian, "solve_dare",
         "the Hamiltonian method is for CARE; DARE uses the symplectic pencil");
  if (p.A.rows() == 0) {
    r.X = Matrix(0, 0);
    r.K = Matrix(B.cols(), 0);
    r.status = Status::kSolved;
    r.relative_residual = 0.0;
    return r;
  }
  extended_pencil(p, true, options, r);
  if (B.cols() == 0 && r.K.size() > 0) r.K = Matrix(0, p.A.rows());
  return r;
}

}  // namespace maglev::mateq
