#include "mateq/riccati.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "core/checks.h"
#include "core/number_text.h"
#include "mateq/detail/lapack.h"
#include "mateq/detail/lu_rcond.h"
#include "mateq/detail/schur_equations.h"
#include "mateq/schur.h"

namespace maglev::mateq {

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

double norm1(const Eigen::Ref<const Matrix>& M) {
  return M.size() == 0 ? 0.0 : M.cwiseAbs().colwise().sum().maxCoeff();
}

struct Problem {
  Matrix A, B, Q, R, S;
};

void demand_symmetric(const Matrix& M, const char* where, const char* name) {
  const double n = M.norm();
  const double asym = (M - M.transpose()).norm();
  if (asym <= kSymmetryTolerance * n) return;  // the message is built only on failure
  demand(false, where,
         std::string(name) + " is not symmetric (‖" + name + " − " + name + "ᵀ‖/‖" + name +
             "‖ = " + significant_text(n > 0 ? asym / n : 0.0, 3) + ")");
}

Problem validated(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B,
                  const Eigen::Ref<const Matrix>& Q, const Eigen::Ref<const Matrix>& R,
                  const Eigen::Ref<const Matrix>& S, const char* where) {
  demand_square(A, where, "A");
  const Eigen::Index n = A.rows();
  if (B.rows() != n)
    demand(
        false, where,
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
  p.Q = (0.5 * (p.Q + p.Q.transpose())).eval();  // eval: the transpose reads p.Q
  p.R = (0.5 * (p.R + p.R.transpose())).eval();  // eval: the transpose reads p.R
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

// Diagonal state scaling x̃ = D·x (D a vector of powers of 2, so exact) that balances the rows
// and columns of the Hamiltonian-like structure [A, G; Q, −Aᵀ] under A → DAD⁻¹, G → DGD,
// Q → D⁻¹QD⁻¹ — a symplectic similarity diag(D, D⁻¹), so the spectrum and the Riccati
// solution (X = D·X̃·D) are unchanged. The Parlett–Reinsch iteration of LAPACK dgebal restricted
// to that structure (Benner, "Symplectic balancing of Hamiltonian matrices", SIAM J. Sci.
// Comput. 22 (2001) 1885–1904).
Vector structured_balancing(const Matrix& A, const Matrix& G, const Matrix& Q) {
  const Eigen::Index n = A.rows();
  Vector d = Vector::Ones(n), dinv = Vector::Ones(n);
  // |A| without its diagonal (a diagonal similarity leaves it alone), stored so that both the
  // row and the column sums of index i are contiguous dot products.
  Matrix absA = A.cwiseAbs();
  absA.diagonal().setZero();
  const Matrix absAt = absA.transpose();
  const Matrix absG = G.cwiseAbs(), absQ = Q.cwiseAbs();  // symmetric: rows = columns
  constexpr int kMaxSweeps = 40;
  constexpr double kMaxExp = 60;  // keep D within 2^±60: beyond that the data is nonsense
  for (int sweep = 0; sweep < kMaxSweeps; ++sweep) {
    bool changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      // Row sum of index i (A row, G row) and column sum (A column, Q column) after scaling,
      // without the diagonal entries of G and Q: d_i → f·d_i multiplies the off-diagonal row
      // by f and the column by 1/f, but G_ii by f² and Q_ii by 1/f².
      const double gii = absG(i, i) * d[i] * d[i], qii = absQ(i, i) * dinv[i] * dinv[i];
      const double r = d[i] * (absAt.col(i).dot(dinv) + absG.col(i).dot(d)) - gii;
      const double c = dinv[i] * (absA.col(i).dot(d) + absQ.col(i).dot(dinv)) - qii;
      if (!(r + gii > 0.0) || !(c + qii > 0.0) || !std::isfinite(r + gii) ||
          !std::isfinite(c + qii))
        continue;
      // The part of Σ|H| that index i touches, as a function of f (convex in log f). The
      // power of 2 is taken from the candidates that balance the off-diagonal sums
      // (√(c/r), dgebal's choice), the diagonal terms ((q/g)^¼) or half the first, whichever
      // gives the least.
      const double before = r + c + 0.5 * (gii + qii);
      auto touched = [&](double f) { return r * f + c / f + 0.5 * (gii * f * f + qii / (f * f)); };
      const double le = std::log2(d[i]);
      double f = 1.0, after = before;
      const double e0 = std::round(0.5 * std::log2((c + qii) / (r + gii)));
      for (double e : {e0, std::round(0.5 * e0),
                       gii > 0.0 && qii > 0.0 ? std::round(0.25 * std::log2(qii / gii)) : 0.0}) {
        if (!std::isfinite(e) || std::abs(e) < 1.0) continue;
        const double fe = std::exp2(std::clamp(le + e, -kMaxExp, kMaxExp)) / d[i];
        const double t = touched(fe);
        if (t < after) {
          after = t;
          f = fe;
        }
      }
      // Accept only a noticeable reduction (dgebal's 0.95 rule), counted exactly: every
      // accepted step lowers Σ|H| by a fixed fraction, so the sweeps cannot cycle (they did when
      // G_ii and Q_ii were counted at the rate f: 40 sweeps back and forth on a 4-state random
      // plant).
      if (f != 1.0 && after < 0.95 * before) {
        d[i] *= f;
        dinv[i] = 1.0 / d[i];
        changed = true;
      }
    }
    if (!changed) break;
  }
  return d;
}

Problem transformed(const Problem& p, const Vector& d) {
  const Vector di = d.cwiseInverse();
  return Problem{d.asDiagonal() * p.A * di.asDiagonal(), d.asDiagonal() * p.B,
                 di.asDiagonal() * p.Q * di.asDiagonal(), p.R, di.asDiagonal() * p.S};
}

// ‖G‖₁ for the condition estimate, G = B R⁻¹ Bᵀ; −1 when R is numerically singular.
double g_norm(const Problem& p) {
  Eigen::PartialPivLU<Matrix> lu(p.R);
  if (!(detail::rcond_1(lu, norm1(p.R)) > kEps)) return -1.0;
  return norm1(p.B * lu.solve(p.B.transpose()));
}

// The residual matrix of (X, K) and the relative residual of riccati.h:
// CARE AᵀX + XA − (XB+S)K + Q, DARE AᵀXA − X − (AᵀXB+S)K + Q.
struct Residual {
  Matrix res;
  double relative = std::numeric_limits<double>::quiet_NaN();
};

Residual residual_of(const Problem& p, bool discrete, const Matrix& X, const Matrix& K) {
  Residual out;
  const Matrix AtX = p.A.transpose() * X;
  double den = 0.0;
  if (discrete) {
    const Matrix AtXA = AtX * p.A;
    const Matrix NK = (AtX * p.B + p.S) * K;
    out.res = AtXA - X - NK + p.Q;
    den = p.Q.norm() + AtXA.norm() + X.norm() + NK.norm();
  } else {
    const Matrix NK = (X * p.B + p.S) * K;
    out.res = AtX + AtX.transpose() - NK + p.Q;
    den = p.Q.norm() + 2 * AtX.norm() + NK.norm();
  }
  const double rn = out.res.norm();
  out.relative = den > 0.0 ? rn / den : rn;
  return out;
}

// The gain of X by the formula of riccati.h: CARE R⁻¹(BᵀX + Sᵀ) (rlu: R's LU),
// DARE (R + BᵀXB)⁻¹(BᵀXA + Sᵀ). False when the matrix to invert is numerically singular.
bool gain_of(const Problem& p, bool discrete, const Eigen::PartialPivLU<Matrix>& rlu,
             const Matrix& X, Matrix& K) {
  const Matrix XB = X * p.B;
  if (!discrete) {
    K = rlu.solve(XB.transpose() + p.S.transpose());
    return K.allFinite();
  }
  const Matrix Rb = p.R + p.B.transpose() * XB;
  const Eigen::PartialPivLU<Matrix> lu(Rb);
  if (!(detail::rcond_1(lu, norm1(Rb)) > kEps)) return false;
  K = lu.solve(XB.transpose() * p.A + p.S.transpose());
  return K.allFinite();
}

// Newton steps on the residual (CARE: Kleinman, IEEE TAC 13 (1968) 114–115; DARE: Hewer, IEEE
// TAC 16 (1971) 382–384). The Fréchet derivative of the Riccati operator at X is the closed-loop
// Lyapunov operator Δ ↦ A_cᵀΔ + ΔA_c (DARE: Stein, Δ ↦ A_cᵀΔA_c − Δ), A_c = A − BK with K the
// gain of X, so Ω(Δ) = −Res(X) gives X + Δ whose residual is that of X squared, to first order.
// Solved by Bartels–Stewart on the real Schur form of A_c. A step is kept only when the relative
// residual falls; the steps stop when it does not, at kRefineResidual or after
// kMaxRefinementSteps. r holds X and K; on return also relative_residual (of the X returned),
// unrefined_residual and refinement_steps.
void refine(const Problem& p, bool discrete, const RiccatiOptions& options,
            const Eigen::PartialPivLU<Matrix>& rlu, bool r_invertible, RiccatiResult& r,
            Residual& res, Residual* known) {
  if (known != nullptr && known->res.size() != 0)
    res = std::move(*known);
  else
    res = residual_of(p, discrete, r.X, r.K);
  if (r.refinement_steps == 0) r.unrefined_residual = res.relative;
  r.relative_residual = res.relative;
  if (!(res.relative > options.refine_above) || options.max_refinement_steps <= 0) return;
  // CARE's gain needs R⁻¹ (a singular R leaves the pencil's K as it is).
  if (!discrete && !r_invertible) return;
  // The steps start from X with the gain of X (for CARE on the pencil route K came from the
  // deflating subspace instead, and (X, K) then has a smaller residual than X alone: the steps
  // must lower the residual of X with its own gain, and replace (X, K) only when they do).
  Matrix X = r.X, K;
  if (!gain_of(p, discrete, rlu, X, K)) return;
  Residual cur = residual_of(p, discrete, X, K);
  const Eigen::Index n = p.A.rows();
  int steps = 0;
  for (int step = 0; step < options.max_refinement_steps; ++step) {
    if (!(cur.relative > options.refine_above)) break;
    const Matrix Ac = p.A - p.B * K;
    const OrderedSchur s = ordered_schur(Ac, [](Complex) { return false; });
    if (s.status != Status::kSolved) break;
    Matrix C = -(s.U.transpose() * cur.res * s.U);
    const bool ok = discrete ? detail::solve_schur_discrete(s.T, C, /*transpose=*/true)
                             : detail::solve_schur_continuous(s.T, C, /*transpose=*/true);
    if (!ok) break;
    const Matrix delta = s.U * C * s.U.transpose();
    Matrix Xn = X + 0.5 * (delta + delta.transpose());
    Matrix Kn(p.B.cols(), n);
    if (!Xn.allFinite() || !gain_of(p, discrete, rlu, Xn, Kn)) break;
    Residual next = residual_of(p, discrete, Xn, Kn);
    if (!(next.relative < cur.relative)) break;
    X = std::move(Xn);
    K = std::move(Kn);
    cur = std::move(next);
    ++steps;
  }
  if (steps == 0 || !(cur.relative < res.relative)) return;
  // The poles of the Schur form belong to the unrefined X: those of the refined closed loop.
  const OrderedSchur cl = ordered_schur(p.A - p.B * K, [](Complex) { return false; });
  if (cl.status != Status::kSolved) return;
  r.closed_loop_poles = cl.eigenvalues;
  r.X = std::move(X);
  r.K = std::move(K);
  res = std::move(cur);
  r.relative_residual = res.relative;
  r.refinement_steps += steps;
}

void finish(const Problem& p, bool discrete, const RiccatiOptions& options,
            const Eigen::PartialPivLU<Matrix>& rlu, bool r_invertible, RiccatiResult& r,
            Residual* known = nullptr) {
  const Eigen::Index n = p.A.rows();
  Residual res;
  refine(p, discrete, options, rlu, r_invertible, r, res, known);
  if (options.estimate_condition && n > 0) {
    const double xn = norm1(r.X);
    if (xn > 0.0) {
      // XB + S (CARE) or AᵀXB + S (DARE)
      const Matrix N =
          discrete ? Matrix(p.A.transpose() * r.X * p.B + p.S) : Matrix(r.X * p.B + p.S);
      const Matrix Ac = p.A - p.B * r.K;
      const double inv = inverse_operator_norm1(Ac, discrete);
      const double an = norm1(p.A), acn = norm1(Ac), gn = g_norm(p);
      // First-order perturbation terms of Q, A and G (or of the product N·K when R is
      // singular and G does not exist).
      const double gterm = gn >= 0.0 ? gn * xn * xn : norm1(N) * norm1(r.K);
      const double num = discrete ? norm1(p.Q) + 2 * an * acn * xn + acn * acn * gterm
                                  : norm1(p.Q) + 2 * an * xn + gterm;
      r.condition_estimate = inv * num / xn;
    }
  }
  if (!std::isfinite(r.relative_residual)) {
    r.status = Status::kNumericalFailure;
    r.message = "the residual is not finite";
  } else if (r.relative_residual > options.residual_tolerance) {
    r.status = Status::kSolvedInaccurately;
    r.message = "relative residual " + significant_text(r.relative_residual, 3) + " above " +
                significant_text(options.residual_tolerance, 3) +
                (std::isfinite(r.condition_estimate)
                     ? " (condition estimate " + significant_text(r.condition_estimate, 3) + ")"
                     : std::string());
  } else {
    r.status = Status::kSolved;
  }
}

// A closed-loop eigenvalue closer to the boundary than √ε (relative) is what a defective
// boundary eigenvalue of the Hamiltonian / pencil (an unobservable mode on the imaginary axis
// or unit circle, e.g.) looks like after rounding: it splits to ±O(√ε). When the estimated
// error of the solution (condition · ε) is at least that distance, stability of A − BK is not
// certified and no stabilising solution is claimed.
void certify_margin(bool discrete, const RiccatiOptions& options, RiccatiResult& r) {
  if (!has_solution(r.status) || !(r.stability_margin < kNearBoundaryMargin)) return;
  const char* boundary = discrete ? "unit circle" : "imaginary axis";
  const double uncertainty = r.condition_estimate * kEps;
  if (std::isfinite(r.condition_estimate) && uncertainty >= r.stability_margin) {
    r.status = Status::kNoStabilizingSolution;
    r.message = std::string("closed-loop eigenvalue within ") +
                significant_text(r.stability_margin, 3) + " (relative) of the " + boundary +
                ", below what the conditioning (estimate " +
                significant_text(r.condition_estimate, 3) +
                ") resolves: no stabilising solution can be certified (e.g. a mode on the " +
                boundary + " that Q does not see)";
  } else if (!std::isfinite(r.condition_estimate) && options.estimate_condition == false) {
    r.status = Status::kSolvedInaccurately;
    r.message = std::string("closed-loop eigenvalue within ") +
                significant_text(r.stability_margin, 3) + " (relative) of the " + boundary +
                ": stability is not certified";
  }
}

// One Newton step (CARE: Kleinman; DARE: Hewer; see refine) on the subspace method's own Schur
// form, which holds the closed loop already: with [U11; U21] the basis of the stable subspace and
// T11 its block, CARE's Hamiltonian gives A_c = U11·T11·U11⁻¹ and DARE's Σ⁻¹ gives
// A_c = U11·T11⁻¹·U11⁻¹. With Δ = U11⁻ᵀ·Y·U11⁻¹ the correction equation becomes the
// quasi-triangular T11ᵀY + YT11 = −U11ᵀ·Res·U11 (CARE) or T11ᵀYT11 − Y = Wᵀ·Res·W with
// W = U11·T11 (DARE; |μ_i μ_j| > 1: nonsingular), so no second Schur form is needed: this is the
// cheap first step, and refine continues on A_c's own Schur form only if it is not enough. Taken
// only when the residual is above options.refine_above, kept only when it falls. `last` receives
// the residual of the (X, K) that r holds on return (in p's coordinates), so that finish need not
// compute it again when p is the caller's problem.
void newton_step_in_schur_basis(const Problem& p, bool discrete,
                                const Eigen::PartialPivLU<Matrix>& rlu, const OrderedSchur& schur,
                                const RiccatiOptions& options, RiccatiResult& r, Residual& last) {
  const Eigen::Index n = p.A.rows();
  if (options.max_refinement_steps <= 0) return;
  Residual res = residual_of(p, discrete, r.X, r.K);
  if (!(res.relative > options.refine_above)) {
    last = std::move(res);
    return;
  }
  auto keep_unrefined = [&] { last = std::move(res); };
  const Matrix U11 = schur.U.topLeftCorner(n, n);
  const auto T11 = schur.T.topLeftCorner(n, n);
  Matrix C;
  if (discrete) {
    const Matrix W = U11 * T11;  // T11 is quasi-triangular: no triangularView
    C = W.transpose() * res.res * W;
  } else {
    C = -(U11.transpose() * res.res * U11);
  }
  const bool ok = discrete ? detail::solve_schur_discrete(T11, C, /*transpose=*/true)
                           : detail::solve_schur_continuous(T11, C, /*transpose=*/true);
  if (!ok) return keep_unrefined();
  const Eigen::PartialPivLU<Matrix> ult(U11.transpose());
  const Matrix Z = ult.solve(C);                              // U11⁻ᵀ·Y
  const Matrix delta = ult.solve(Z.transpose()).transpose();  // U11⁻ᵀ·Y·U11⁻¹
  if (!delta.allFinite()) return keep_unrefined();
  Matrix X = r.X + 0.5 * (delta + delta.transpose()), K;
  if (!gain_of(p, discrete, rlu, X, K)) return keep_unrefined();
  Residual next = residual_of(p, discrete, X, K);
  if (!(next.relative < res.relative)) return keep_unrefined();
  r.X = std::move(X);
  r.K = std::move(K);
  last = std::move(next);
  // Counted as refinement (refine adds its steps); the residual before it is measured in the
  // coordinates of the solve (balanced, cost-scaled X back to σ·X̃).
  r.unrefined_residual = res.relative;
  r.refinement_steps = 1;
}

// The equivalent equation without cross term, shared by the Hamiltonian (CARE) and symplectic
// (DARE) routes: Ã = A − B R⁻¹Sᵀ, G = B R⁻¹Bᵀ, Q̃ = Q − S R⁻¹Sᵀ (G, Q̃ symmetrised).
struct WithoutCrossTerm {
  Matrix At, G, Qt;
};
// g_known: B R⁻¹Bᵀ of p when the caller has it already (from the balancing), else null.
WithoutCrossTerm without_cross_term(const Problem& p, const Eigen::PartialPivLU<Matrix>& rlu,
                                    const Matrix* g_known) {
  WithoutCrossTerm w;
  if (g_known != nullptr)
    w.G = *g_known;
  else
    w.G = p.B * rlu.solve(p.B.transpose());      // B R⁻¹Bᵀ
  w.G = (0.5 * (w.G + w.G.transpose())).eval();  // eval: the transpose reads w.G
  if (p.S.isZero(0.0)) {
    // The common case S = 0: Ã = A and Q̃ = Q (already symmetric) without the products.
    w.At = p.A;
    w.Qt = p.Q;
    return w;
  }
  const Matrix RiSt = rlu.solve(p.S.transpose());  // R⁻¹Sᵀ
  w.Qt = p.Q - p.S * RiSt;
  w.Qt = (0.5 * (w.Qt + w.Qt.transpose())).eval();  // eval: the transpose reads w.Qt
  w.At = p.A - p.B * RiSt;
  return w;
}

// CARE by the Hamiltonian of the equivalent equation without cross term:
// Ã = A − B R⁻¹Sᵀ, G = B R⁻¹Bᵀ, Q̃ = Q − S R⁻¹Sᵀ; H = [Ã, −σG; −Q̃/σ, −Ãᵀ], X = σ·X̃.
void care_hamiltonian(const Problem& p, const Eigen::PartialPivLU<Matrix>& rlu,
                      const Matrix* g_known, const RiccatiOptions& options, RiccatiResult& r,
                      Residual& last) {
  const Eigen::Index n = p.A.rows();
  const auto [At, G, Qt] = without_cross_term(p, rlu, g_known);
  const double sigma = options.scale ? cost_scaling(norm1(Qt), norm1(G)) : 1.0;
  Matrix H(2 * n, 2 * n);
  H << At, -sigma * G, -Qt / sigma, -At.transpose();
  OrderedSchur schur;
  const SubspaceSolution sub = riccati_from_hamiltonian(H, options.subspace, &schur);
  r.scaling_factor = sigma;
  r.method_used = RiccatiMethod::kHamiltonian;
  copy_subspace_outcome(sub, n, r);
  if (sub.status != Status::kSolved) return;
  r.X = sigma * sub.X;
  r.K = rlu.solve(p.B.transpose() * r.X + p.S.transpose());
  newton_step_in_schur_basis(p, false, rlu, schur, options, r, last);
}

// DARE by the ordered Schur form of Σ⁻¹ for the equivalent equation without cross term
// (Ã = A − B R⁻¹Sᵀ, G = B R⁻¹Bᵀ, Q̃ = Q − S R⁻¹Sᵀ), cost-scaled by σ as care_hamiltonian:
// Σ⁻¹ = [Ã⁻¹, σÃ⁻¹G; Q̃Ã⁻¹/σ, Ãᵀ + Q̃Ã⁻¹G], X = σ·X̃. False (r untouched) when Ã is too
// ill-conditioned to invert; the caller then uses the pencil.
bool dare_symplectic(const Problem& p, const Eigen::PartialPivLU<Matrix>& rlu,
                     const Matrix* g_known, const RiccatiOptions& options, RiccatiResult& r,
                     Residual& last) {
  const Eigen::Index n = p.A.rows();
  const auto [At, G, Qt] = without_cross_term(p, rlu, g_known);
  const Eigen::PartialPivLU<Matrix> alu(At);
  if (!(detail::rcond_1(alu, norm1(At)) >= options.symplectic_min_rcond_a)) return false;
  const double sigma = options.scale ? cost_scaling(norm1(Qt), norm1(G)) : 1.0;
  Matrix Sinv(2 * n, 2 * n);
  Sinv.topRows(n).leftCols(n).setIdentity();
  Sinv.topRows(n).rightCols(n) = sigma * G;
  Sinv.topRows(n) = alu.solve(Sinv.topRows(n));  // [Ã⁻¹, σÃ⁻¹G]
  Sinv.bottomLeftCorner(n, n).noalias() = (Qt / sigma) * Sinv.topLeftCorner(n, n);
  Sinv.bottomRightCorner(n, n) = At.transpose();
  Sinv.bottomRightCorner(n, n).noalias() += Qt * Sinv.topLeftCorner(n, n) * G;
  OrderedSchur schur;
  const SubspaceSolution sub = riccati_from_symplectic(Sinv, options.subspace, &schur);
  r.scaling_factor = sigma;
  r.method_used = RiccatiMethod::kSymplectic;
  copy_subspace_outcome(sub, n, r);
  if (sub.status != Status::kSolved) return true;
  r.X = sigma * sub.X;
  const Matrix XB = r.X * p.B;
  const Matrix Rb = p.R + p.B.transpose() * XB;
  Eigen::PartialPivLU<Matrix> lu(Rb);
  const double rc = detail::rcond_1(lu, norm1(Rb));
  if (!(rc > kEps)) {
    r.status = Status::kNumericalFailure;
    r.message = "R + BᵀXB is singular (rcond " + significant_text(rc, 3) + ")";
    return true;
  }
  r.K = lu.solve(XB.transpose() * p.A + p.S.transpose());
  newton_step_in_schur_basis(p, true, rlu, schur, options, r, last);
  return true;
}

// The 1-norm of the cost-scaled Hamiltonian [Ã, −G; −Q̃, −Ãᵀ] (G, Q̃ scaled already), the
// scale of SubspaceSolution::stability_margin in continuous time.
double hamiltonian_norm1(const Matrix& At, const Matrix& G, const Matrix& Qt) {
  const Vector left =
      At.cwiseAbs().colwise().sum().transpose() + Qt.cwiseAbs().colwise().sum().transpose();
  const Vector right = G.cwiseAbs().colwise().sum().transpose() + At.cwiseAbs().rowwise().sum();
  return std::max(left.maxCoeff(), right.maxCoeff());
}

// The eigenvalues of an upper quasi-triangular T (a real Schur form): its 1×1 blocks and the
// pairs of its 2×2 blocks.
ComplexVector quasi_triangular_eigenvalues(const Matrix& T) {
  const Eigen::Index n = T.rows();
  ComplexVector l(n);
  for (Eigen::Index i = 0; i < n;) {
    if (i + 1 < n && T(i + 1, i) != 0.0) {
      const double a = T(i, i), b = T(i, i + 1), c = T(i + 1, i), d = T(i + 1, i + 1);
      const double m = 0.5 * (a + d), h = 0.5 * (a - d), disc = h * h + b * c;
      const double s = std::sqrt(std::abs(disc));
      l[i] = disc < 0.0 ? Complex(m, s) : Complex(m + s, 0.0);
      l[i + 1] = disc < 0.0 ? Complex(m, -s) : Complex(m - s, 0.0);
      i += 2;
    } else {
      l[i] = Complex(T(i, i), 0.0);
      ++i;
    }
  }
  return l;
}

// Newton steps (see refine) on one real Schur form A_c = U·T·Uᵀ of the closed loop of the X
// that r holds on entry: the first is the Newton step, the later ones are chord steps with the
// same derivative (Ω of the entry X), which still gain as long as X moves by little, as a
// solution at rounding level of its residual does. Each step kept only when the residual falls;
// `res` holds the residual of the (X, K) in r on return. r.unrefined_residual and
// r.refinement_steps record what happened, as newton_step_in_schur_basis.
void chord_newton_steps(const Problem& p, bool discrete, const Eigen::PartialPivLU<Matrix>& rlu,
                        const Matrix& U, const Matrix& T, const RiccatiOptions& options,
                        RiccatiResult& r, Residual& res) {
  const double unrefined = res.relative;
  int steps = 0;
  for (int step = 0; step < options.max_refinement_steps; ++step) {
    if (!(res.relative > options.refine_above)) break;
    Matrix C = -(U.transpose() * res.res * U);
    const bool ok = discrete ? detail::solve_schur_discrete(T, C, /*transpose=*/true)
                             : detail::solve_schur_continuous(T, C, /*transpose=*/true);
    if (!ok) break;
    const Matrix delta = U * C * U.transpose();
    Matrix X = r.X + 0.5 * (delta + delta.transpose()), K;
    if (!X.allFinite() || !gain_of(p, discrete, rlu, X, K)) break;
    Residual next = residual_of(p, discrete, X, K);
    if (!(next.relative < res.relative)) break;
    r.X = std::move(X);
    r.K = std::move(K);
    res = std::move(next);
    ++steps;
  }
  if (steps > 0) {
    r.unrefined_residual = unrefined;
    r.refinement_steps = steps;
  }
}

// The closed-loop eigenvalues of A − BK (n×n: a real Schur form, with its vectors only when the
// residual asks for Newton steps, which then run on it) into r, with their distance to the
// boundary measured as SubspaceSolution::stability_margin (continuous: min |Re λ|/hnorm;
// discrete: min (1 − |λ|)). An empty string when all are stable and farther from the boundary
// than the subspace methods' axis tolerance, else the reason the doubling route is left.
// `res` holds the residual of the (X, K) in r on return.
std::string certify_closed_loop(const Problem& p, bool discrete, double hnorm,
                                const Eigen::PartialPivLU<Matrix>& rlu,
                                const RiccatiOptions& options, RiccatiResult& r, Residual& res) {
  res = residual_of(p, discrete, r.X, r.K);
  const bool newton = options.max_refinement_steps > 0 && res.relative > options.refine_above;
  const Eigen::RealSchur<Matrix> schur(p.A - p.B * r.K, /*computeU=*/newton);
  if (schur.info() != Eigen::Success) return "the closed-loop eigenvalues did not converge";
  r.closed_loop_poles = quasi_triangular_eigenvalues(schur.matrixT());
  double margin = std::numeric_limits<double>::infinity();
  for (const Complex& l : r.closed_loop_poles) {
    const double d = discrete ? 1.0 - std::abs(l) : -l.real() / hnorm;
    margin = std::min(margin, d);
  }
  r.stability_margin = margin;
  r.cond_u11 = 1.0;  // the basis [I; X] of the stable subspace
  if (!(margin > options.subspace.axis_tolerance))
    return std::string("closed-loop eigenvalue ") + (margin > 0.0 ? "within " : "beyond ") +
           significant_text(std::abs(margin), 3) + " (relative) of the " +
           (discrete ? "unit circle" : "imaginary axis");
  if (newton)
    chord_newton_steps(p, discrete, rlu, schur.matrixU(), schur.matrixT(), options, r, res);
  return {};
}

// CARE or DARE by the structure-preserving doubling algorithm (doubling.h) on the equivalent
// equation without cross term, cost-scaled by σ as care_hamiltonian (X = σ·X̃): DARE directly
// (Ã need not be invertible), CARE through the Cayley transform with cayley_shift's γ. Gain,
// closed-loop eigenvalues and the first Newton steps in p's coordinates. False, with the
// reason, when the doubling breaks down, does not converge, or leaves a closed loop that is not
// certifiably stable. `last` receives the residual of the (X, K) in r (in p's coordinates).
bool riccati_by_doubling(const Problem& p, bool discrete, const Eigen::PartialPivLU<Matrix>& rlu,
                         const Matrix* g_known, const RiccatiOptions& options, RiccatiResult& r,
                         std::string& reason, Residual& last) {
  const auto [At, G, Qt] = without_cross_term(p, rlu, g_known);
  const double sigma = options.scale ? cost_scaling(norm1(Qt), norm1(G)) : 1.0;
  const Matrix Gs = sigma * G, Qs = Qt / sigma;
  const DoublingSolution d =
      discrete ? dare_by_doubling(At, Gs, Qs, options.doubling)
               : care_by_doubling(At, Gs, Qs, cayley_shift(At, Gs, Qs), options.doubling);
  r.doubling_steps = d.steps;
  r.scaling_factor = sigma;
  r.method_used = RiccatiMethod::kDoubling;
  if (d.status != Status::kSolved) {
    reason = d.message;
    return false;
  }
  r.X = sigma * d.X;
  if (!gain_of(p, discrete, rlu, r.X, r.K)) {
    reason = discrete ? "R + BᵀXB is singular at the doubling solution"
                      : "the gain of the doubling solution is not finite";
    return false;
  }
  reason = certify_closed_loop(p, discrete, discrete ? 1.0 : hamiltonian_norm1(At, Gs, Qs), rlu,
                               options, r, last);
  return reason.empty();
}

// CARE or DARE by ordered QZ of the compressed extended pencil.
void extended_pencil(const Problem& p, bool discrete, const RiccatiOptions& options,
                     RiccatiResult& r) {
  const Eigen::Index n = p.A.rows(), m = p.B.cols();
  const double bn = norm1(p.B);
  const double sigma =
      options.scale && norm1(p.R) > 0.0 ? cost_scaling(norm1(p.Q), bn * bn / norm1(p.R)) : 1.0;
  const CompressedPencil c = compress_extended_pencil(p, sigma, discrete);
  r.scaling_factor = sigma;
  r.method_used = RiccatiMethod::kExtendedPencil;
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
  copy_subspace_outcome(sub, n, r);
  if (sub.status != Status::kSolved) return;
  r.X = sigma * sub.X;
  if (discrete) {
    // K = (R + BᵀXB)⁻¹(BᵀXA + Sᵀ); R + BᵀXB may be indefinite (H∞) but must be invertible.
    const Matrix XB = r.X * p.B;
    const Matrix Rb = p.R + p.B.transpose() * XB;
    Eigen::PartialPivLU<Matrix> lu(Rb);
    const double rc = detail::rcond_1(lu, norm1(Rb));
    if (!(rc > kEps)) {
      r.status = Status::kNumericalFailure;
      r.message = "R + BᵀXB is singular (rcond " + significant_text(rc, 3) + ")";
      return;
    }
    r.K = lu.solve(XB.transpose() * p.A + p.S.transpose());
  } else {
    // The input part of the deflating subspace: L·[Z1; U3] = M·[Z1; 0]·Λ, Λ = T11⁻¹S11, whose
    // last m rows give Lw·U3 = Mb·Z1·Λ − Lb·Z1, and u = −Kx: K = −U3·Z11⁻¹. Never forms R⁻¹,
    // so it holds for an ill-conditioned R.
    const Matrix Z1 = qz.Z.leftCols(n);
    const Matrix Lambda =
        qz.T.topLeftCorner(n, n).triangularView<Eigen::Upper>().solve(qz.S.topLeftCorner(n, n));
    Matrix U3 = c.Mb * Z1 * Lambda - c.Lb * Z1;
    c.Lw.triangularView<Eigen::Lower>().solveInPlace(U3);
    const Matrix Z11 = Z1.topRows(n);
    r.K = -Z11.transpose().partialPivLu().solve(U3.transpose()).transpose();
  }
}

// The problem in balanced state coordinates x̃ = D·x (structured_balancing; none at n = 1,
// where the diagonal similarity only trades G against Q, g·d², q/d², which the cost scaling σ
// of each route does already), with G = B R⁻¹Bᵀ scaled alike for the Hamiltonian, symplectic and
// doubling routes (D·G·D: powers of 2, so the same numbers as forming it again from D·B).
struct BalancedProblem {
  Vector d;
  bool balanced = false;
  Matrix G;              // for the balancing: B R⁻¹Bᵀ, or B Bᵀ/‖R‖₁ for a singular R
  bool exact_g = false;  // G is B R⁻¹Bᵀ (R invertible)
  Problem storage;       // the transformed problem when balanced
  const Problem& of(const Problem& p) const { return balanced ? storage : p; }
  const Matrix* g_known() const { return exact_g ? &G : nullptr; }
  // X = D·X̃·D, K = K̃·D.
  void back_transform(RiccatiResult& r) const {
    if (!balanced) return;
    r.X = d.asDiagonal() * r.X * d.asDiagonal();
    r.K = r.K * d.asDiagonal();
  }
};
BalancedProblem balance_problem(const Problem& p, const Eigen::PartialPivLU<Matrix>& rlu,
                                double rcond_r, const RiccatiOptions& options) {
  const Eigen::Index n = p.A.rows();
  BalancedProblem b;
  b.d = Vector::Ones(n);
  if (options.scale && n > 1) {
    b.G = rcond_r > kEps ? Matrix(p.B * rlu.solve(p.B.transpose()))
                         : Matrix(p.B * p.B.transpose() / norm1(p.R));
    b.d = structured_balancing(p.A, b.G, p.Q);
  }
  b.balanced = (b.d.array() != 1.0).any();
  if (b.balanced) {
    b.G = b.d.asDiagonal() * b.G * b.d.asDiagonal();
    b.storage = transformed(p, b.d);  // no copy of an unbalanced problem
  }
  b.exact_g = b.G.size() != 0 && rcond_r > kEps;
  return b;
}

// The doubling route in the driver: solve b's problem, transform back, finish (residual, Newton
// steps, condition estimate) and certify the margin. True when r is the result to return: the
// doubling was asked for by name (its failure then named in r), or under kAuto it is solved
// with a residual at rounding level. False with the reason otherwise, for the Schur routes to
// solve.
bool doubling_route(const Problem& p, const BalancedProblem& b, bool discrete,
                    const Eigen::PartialPivLU<Matrix>& rlu, const RiccatiOptions& options,
                    RiccatiResult& r, std::string& reason) {
  const bool explicit_doubling = options.method == RiccatiMethod::kDoubling;
  Residual known;  // the residual riccati_by_doubling leaves, reused when b leaves p unbalanced
  if (!riccati_by_doubling(b.of(p), discrete, rlu, b.g_known(), options, r, reason, known)) {
    if (!explicit_doubling) return false;
    r.status = Status::kNumericalFailure;
    r.message = reason;
    return true;
  }
  b.back_transform(r);
  finish(p, discrete, options, rlu, true, r, b.balanced ? nullptr : &known);
  certify_margin(discrete, options, r);
  if (explicit_doubling ||
      (r.status == Status::kSolved && r.relative_residual <= kDoublingAcceptResidual))
    return true;
  reason = r.status != Status::kSolved
               ? (r.message.empty() ? std::string("not solved") : r.message)
               : "relative residual " + significant_text(r.relative_residual, 3) + " above " +
                     significant_text(kDoublingAcceptResidual, 3);
  return false;
}

// The route for `options.method` (kAuto resolved by R's conditioning); nullopt, with the
// failure in r, when the method asked for needs an R⁻¹ that a singular R does not have.
std::optional<RiccatiMethod> choose_method(bool discrete, double rcond_r,
                                           const RiccatiOptions& options, RiccatiResult& r) {
  auto needs_inverse = [&](const char* what) {
    r.status = Status::kNumericalFailure;
    r.message = "R is singular (rcond " + significant_text(rcond_r, 3) + "): " + what +
                "; use the extended pencil";
    return std::nullopt;
  };
  RiccatiMethod method = options.method;
  if (discrete) {
    demand(method != RiccatiMethod::kHamiltonian, "solve_dare",
           "the Hamiltonian method is for CARE; DARE uses the symplectic pencil or matrix");
    if (method == RiccatiMethod::kSymplectic) {
      if (!(rcond_r > kEps)) return needs_inverse("the symplectic matrix needs R⁻¹");
    } else if (method == RiccatiMethod::kAuto) {
      method = rcond_r >= options.hamiltonian_min_rcond_r ? RiccatiMethod::kSymplectic
                                                          : RiccatiMethod::kExtendedPencil;
    }
  } else if (method == RiccatiMethod::kAuto) {
    method = rcond_r >= options.hamiltonian_min_rcond_r ? RiccatiMethod::kHamiltonian
                                                        : RiccatiMethod::kExtendedPencil;
  }
  if (method == RiccatiMethod::kHamiltonian && !(rcond_r > kEps))
    return needs_inverse("the Hamiltonian method needs R⁻¹");
  if (options.method == RiccatiMethod::kDoubling && !(rcond_r > kEps))
    return needs_inverse("the doubling needs R⁻¹");
  return method;
}

// The symplectic route of DARE. True when r is the result to return: solved (under kAuto with
// a residual at rounding level), or asked for by name. False under kAuto otherwise (Ã
// ill-conditioned, a failed check, a larger residual), for the pencil, which forms no inverse.
bool symplectic_route(const Problem& p, const BalancedProblem& b, Eigen::Index m_user,
                      const Eigen::PartialPivLU<Matrix>& rlu, double rcond_r,
                      const RiccatiOptions& options, RiccatiResult& r) {
  const bool fallback = options.method == RiccatiMethod::kAuto;
  Residual known;  // the residual dare_symplectic leaves, reused when b leaves p unbalanced
  const bool tried = dare_symplectic(b.of(p), rlu, b.g_known(), options, r, known);
  if (!tried && !fallback) {
    r.status = Status::kNumericalFailure;
    r.message =
        "Ã = A − BR⁻¹Sᵀ is too ill-conditioned to invert for the symplectic matrix; "
        "use the extended pencil";
    return true;
  }
  if (tried && r.status == Status::kSolved) {
    b.back_transform(r);
    finish(p, true, options, rlu, rcond_r > kEps, r, b.balanced ? nullptr : &known);
    if (!fallback ||
        (r.status == Status::kSolved && r.relative_residual <= kSymplecticAcceptResidual)) {
      certify_margin(true, options, r);
      if (m_user == 0) r.K = Matrix(0, p.A.rows());
      return true;
    }
  } else if (!fallback) {
    return true;
  }
  return false;
}

// The Hamiltonian (CARE) or extended-pencil route, finished and certified.
void schur_route(const Problem& p, const BalancedProblem& b, bool discrete, RiccatiMethod method,
                 Eigen::Index m_user, const Eigen::PartialPivLU<Matrix>& rlu, double rcond_r,
                 const RiccatiOptions& options, RiccatiResult& r) {
  Residual known;  // the residual care_hamiltonian leaves, reused when b leaves p unbalanced
  if (method == RiccatiMethod::kHamiltonian)
    care_hamiltonian(b.of(p), rlu, b.g_known(), options, r, known);
  else
    extended_pencil(b.of(p), discrete, options, r);
  if (r.status != Status::kSolved) return;
  b.back_transform(r);
  finish(p, discrete, options, rlu, rcond_r > kEps, r, b.balanced ? nullptr : &known);
  certify_margin(discrete, options, r);
  if (m_user == 0) r.K = Matrix(0, p.A.rows());
}

// Shared driver: balance the state coordinates, solve (the doubling first under kAuto with an
// invertible R, kept when it is certified stable and accurate; else the reason is recorded and
// a Schur route solves), transform back, check on the original.
RiccatiResult solve_riccati(const Problem& p, bool discrete, Eigen::Index m_user,
                            const RiccatiOptions& options) {
  RiccatiResult r;
  const Eigen::Index n = p.A.rows();
  if (n == 0) {
    r.X = Matrix(0, 0);
    r.K = Matrix(m_user, 0);
    r.status = Status::kSolved;
    r.relative_residual = 0.0;
    return r;
  }
  Eigen::PartialPivLU<Matrix> rlu(p.R);
  const double rcond_r = detail::rcond_1(rlu, norm1(p.R));
  std::optional<RiccatiMethod> method = choose_method(discrete, rcond_r, options, r);
  if (!method) return r;
  const BalancedProblem b = balance_problem(p, rlu, rcond_r, options);
  std::string reason;
  int doubling_steps = 0;
  auto done = [&]() -> RiccatiResult& {
    r.fallback_reason = reason;
    if (r.method_used != RiccatiMethod::kDoubling) r.doubling_steps = doubling_steps;
    return r;
  };
  if (options.method == RiccatiMethod::kDoubling ||
      (options.method == RiccatiMethod::kAuto && options.try_doubling &&
       *method != RiccatiMethod::kExtendedPencil)) {
    if (doubling_route(p, b, discrete, rlu, options, r, reason)) {
      // A solved problem without inputs of the user's has a K of no rows.
      if (m_user == 0 && has_solution(r.status)) r.K = Matrix(0, n);
      return r;
    }
    doubling_steps = r.doubling_steps;
    r = RiccatiResult{};
  }
  if (*method == RiccatiMethod::kSymplectic) {
    if (symplectic_route(p, b, m_user, rlu, rcond_r, options, r)) return done();
    r = RiccatiResult{};
    method = RiccatiMethod::kExtendedPencil;
  }
  schur_route(p, b, discrete, *method, m_user, rlu, rcond_r, options, r);
  return done();
}

}  // namespace

RiccatiResult solve_care(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B,
                         const Eigen::Ref<const Matrix>& Q, const Eigen::Ref<const Matrix>& R,
                         const Eigen::Ref<const Matrix>& S, const RiccatiOptions& options) {
  return solve_riccati(validated(A, B, Q, R, S, "solve_care"), false, B.cols(), options);
}

RiccatiResult solve_dare(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B,
                         const Eigen::Ref<const Matrix>& Q, const Eigen::Ref<const Matrix>& R,
                         const Eigen::Ref<const Matrix>& S, const RiccatiOptions& options) {
  return solve_riccati(validated(A, B, Q, R, S, "solve_dare"), true, B.cols(), options);
}

}  // namespace maglev::mateq
