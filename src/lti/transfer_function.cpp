#include "lti/transfer_function.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/checks.h"
#include "lti/analysis.h"

namespace maglev::lti {

namespace {

std::string entry_name(std::size_t i, std::size_t j) {
  // built by append: GCC 12's -Wrestrict misfires on "(" + std::to_string(...) chains
  std::string s = "(";
  s.append(std::to_string(i)).append(",").append(std::to_string(j)).append(")");
  return s;
}

// Controllable canonical form of one proper entry (Kailath 1980, §2.1):
//   A = [−a1 −a2 … −an; I 0],  B = e1,  C = [r1 … rn],  D = b0,
// for den = xⁿ + a1 xⁿ⁻¹ + … + an and num = b0 den + r1 xⁿ⁻¹ + … + rn.
StateSpace controllable_canonical(const Polynomial& num_in, const Polynomial& den_in, double Ts,
                                  const std::string& where) {
  const Polynomial den = trim_polynomial(den_in), num = trim_polynomial(num_in);
  demand(den(0) != 0.0, where, "denominator is zero");
  const Eigen::Index n = den.size() - 1;
  demand(num.size() - 1 <= n || (num.size() == 1 && num(0) == 0.0), where,
         "improper transfer function (numerator degree " + std::to_string(num.size() - 1) +
             " > denominator degree " + std::to_string(n) + ")");
  const double lead = den(0);
  const Polynomial a = den / lead;
  Polynomial b = Polynomial::Zero(n + 1);
  b.tail(std::min(num.size(), n + 1)) = num.tail(std::min(num.size(), n + 1)) / lead;
  Matrix D(1, 1);
  D(0, 0) = b(0);
  if (n == 0) return StateSpace::gain(D, Ts);
  Matrix A = Matrix::Zero(n, n), B = Matrix::Zero(n, 1), C(1, n);
  A.row(0) = -a.tail(n).transpose();
  if (n > 1) A.bottomLeftCorner(n - 1, n - 1).setIdentity();
  B(0, 0) = 1.0;
  C.row(0) = (b.tail(n) - b(0) * a.tail(n)).transpose();
  return StateSpace(std::move(A), std::move(B), std::move(C), std::move(D), Ts);
}

}  // namespace

Complex evaluate_polynomial(const Polynomial& p, Complex x) {
  Complex v = 0.0;
  for (Eigen::Index k = 0; k < p.size(); ++k) v = v * x + p(k);
  return v;
}

Polynomial polynomial_from_roots(const ComplexVector& roots) {
  const Eigen::Index n = roots.size();
  ComplexVector c = ComplexVector::Zero(n + 1);
  c(0) = 1.0;
  for (Eigen::Index k = 0; k < n; ++k)
    for (Eigen::Index i = k + 1; i >= 1; --i) c(i) -= roots(k) * c(i - 1);
  return c.real();
}

Polynomial trim_polynomial(const Polynomial& p) {
  Eigen::Index k = 0;
  while (k + 1 < p.size() && p(k) == 0.0) ++k;
  if (p.size() == 0) return Polynomial::Zero(1);
  return p.tail(p.size() - k);
}

Polynomial multiply_polynomials(const Polynomial& a, const Polynomial& b) {
  if (a.size() == 0 || b.size() == 0) return Polynomial::Zero(1);
  Polynomial c = Polynomial::Zero(a.size() + b.size() - 1);
  for (Eigen::Index i = 0; i < a.size(); ++i)
    for (Eigen::Index j = 0; j < b.size(); ++j) c(i + j) += a(i) * b(j);
  return c;
}

Polynomial add_polynomials(const Polynomial& a, const Polynomial& b) {
  const Eigen::Index n = std::max(a.size(), b.size());
  Polynomial c = Polynomial::Zero(n);
  c.tail(a.size()) += a;
  c.tail(b.size()) += b;
  return c;
}

namespace {

/// p(ω₀σ), ω₀ = |c[n]/c[0]|^(1/n): the coefficient of σᵏ is c_k ω₀ᵏ.
Polynomial frequency_scaled(const Polynomial& p, double w0) {
  const Eigen::Index n = p.size() - 1;
  Polynomial q(p.size());
  double wk = 1.0;
  for (Eigen::Index k = 0; k <= n; ++k) {  // k = power of x
    q(n - k) = p(n - k) * wk;
    wk *= w0;
  }
  return q;
}

double scale_frequency(const Polynomial& p) {
  return std::pow(std::abs(p(p.size() - 1) / p(0)), 1.0 / static_cast<double>(p.size() - 1));
}

/// frequency_scaled and divided by its largest coefficient's magnitude (entries O(1)).
Polynomial balanced(const Polynomial& p) {
  if (p.size() == 1 || p(p.size() - 1) == 0.0) return p;
  Polynomial q = frequency_scaled(p, scale_frequency(p));
  return q / q.cwiseAbs().maxCoeff();
}

}  // namespace

bool is_hurwitz(const Polynomial& p_in) {
  if (!p_in.allFinite()) return false;
  Polynomial p = trim_polynomial(p_in);
  if (p.size() == 1) return p(0) != 0.0;  // a nonzero constant has no roots
  if (p(0) < 0.0) p = -p;
  // A necessary condition that also removes x = 0 roots: all coefficients positive.
  if (!(p.array() > 0.0).all()) return false;
  p = balanced(p);
  const auto n = static_cast<std::size_t>(p.size() - 1);
  // Routh array, two rows at a time.
  std::vector<double> r0, r1;
  for (std::size_t i = 0; i <= n; i += 2) r0.push_back(p(static_cast<Eigen::Index>(i)));
  for (std::size_t i = 1; i <= n; i += 2) r1.push_back(p(static_cast<Eigen::Index>(i)));
  // A relative floor below which a first-column entry is indistinguishable from zero: the
  // entries are O(1) after scaling, rounding in each row elimination adds O(n·eps).
  const double zero_floor = 64.0 * static_cast<double>(n) * std::numeric_limits<double>::epsilon();
  for (std::size_t row = 1; row <= n; ++row) {
    if (r1.empty() || !(r1[0] > zero_floor * std::max(1.0, std::abs(r0[0])))) return false;
    std::vector<double> r2(r0.empty() ? 0 : r0.size() - 1, 0.0);
    for (std::size_t j = 0; j + 1 < r0.size(); ++j) {
      const double b = (j + 1 < r1.size()) ? r1[j + 1] : 0.0;
      r2[j] = r0[j + 1] - r0[0] * b / r1[0];
    }
    r0 = std::move(r1);
    r1 = std::move(r2);
  }
  return true;
}

ComplexVector polynomial_roots(const Polynomial& p_in) {
  Polynomial p = trim_polynomial(p_in);
  Eigen::Index at_origin = 0;
  while (p.size() > 1 && p(p.size() - 1) == 0.0) {
    ++at_origin;
    p.conservativeResize(p.size() - 1);
  }
  const Eigen::Index n = p.size() - 1;
  ComplexVector roots = ComplexVector::Zero(at_origin + n);
  if (n == 0) return roots;
  const double w0 = scale_frequency(p);
  const Polynomial q = frequency_scaled(p, w0);
  Matrix C = Matrix::Zero(n, n);
  for (Eigen::Index j = 0; j < n; ++j) C(0, j) = -q(j + 1) / q(0);
  for (Eigen::Index i = 1; i < n; ++i) C(i, i - 1) = 1.0;
  Eigen::EigenSolver<Matrix> es(C, false);
  for (Eigen::Index i = 0; i < n; ++i) roots(at_origin + i) = es.eigenvalues()(i) * w0;
  return roots;
}

TransferFunction::TransferFunction(Entries num, Entries den, double Ts)
    : num_(std::move(num)), den_(std::move(den)), Ts_(Ts) {
  constexpr std::string_view where = "TransferFunction";
  demand(std::isfinite(Ts_) && Ts_ >= 0.0, where, "Ts must be a finite number >= 0");
  demand(num_.size() == den_.size(), where, "numerator and denominator have different row counts");
  const std::size_t m = num_.empty() ? 0 : num_[0].size();
  for (std::size_t i = 0; i < num_.size(); ++i) {
    demand(num_[i].size() == m && den_[i].size() == m, where,
           "row " + std::to_string(i) + " has a different number of columns");
    for (std::size_t j = 0; j < m; ++j) {
      const std::string e = entry_name(i, j);
      demand(num_[i][j].size() > 0, where, "empty numerator " + e);
      demand(den_[i][j].size() > 0, where, "empty denominator " + e);
      demand(num_[i][j].allFinite(), where, "numerator " + e + " is not finite");
      demand(den_[i][j].allFinite(), where, "denominator " + e + " is not finite");
      demand((den_[i][j].array() != 0.0).any(), where, "denominator " + e + " is zero");
    }
  }
  nu_ = static_cast<Eigen::Index>(m);
}

TransferFunction TransferFunction::siso(Polynomial num, Polynomial den, double Ts) {
  return TransferFunction({{std::move(num)}}, {{std::move(den)}}, Ts);
}

TransferFunction TransferFunction::gain(const Matrix& K, double Ts) {
  Entries num(static_cast<std::size_t>(K.rows()),
              std::vector<Polynomial>(static_cast<std::size_t>(K.cols())));
  Entries den = num;
  for (Eigen::Index i = 0; i < K.rows(); ++i)
    for (Eigen::Index j = 0; j < K.cols(); ++j) {
      num[i][j] = Polynomial::Constant(1, K(i, j));
      den[i][j] = Polynomial::Ones(1);
    }
  TransferFunction tf(std::move(num), std::move(den), Ts);
  tf.nu_ = K.cols();
  return tf;
}

const Polynomial& TransferFunction::num(Eigen::Index i, Eigen::Index j) const {
  demand(i >= 0 && i < ny() && j >= 0 && j < nu(), "TransferFunction::num", "index out of range");
  return num_[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
}

const Polynomial& TransferFunction::den(Eigen::Index i, Eigen::Index j) const {
  demand(i >= 0 && i < ny() && j >= 0 && j < nu(), "TransferFunction::den", "index out of range");
  return den_[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
}

bool TransferFunction::is_proper() const {
  for (std::size_t i = 0; i < num_.size(); ++i)
    for (std::size_t j = 0; j < num_[i].size(); ++j) {
      const Polynomial n = trim_polynomial(num_[i][j]), d = trim_polynomial(den_[i][j]);
      if (n.size() > d.size() && !(n.size() == 1 && n(0) == 0.0)) return false;
    }
  return true;
}

ComplexMatrix TransferFunction::evaluate(Complex x) const {
  ComplexMatrix G(ny(), nu());
  for (Eigen::Index i = 0; i < ny(); ++i)
    for (Eigen::Index j = 0; j < nu(); ++j) {
      const Complex d = evaluate_polynomial(den(i, j), x);
      G(i, j) = d == 0.0 ? Complex(std::numeric_limits<double>::infinity(), 0.0)
                         : evaluate_polynomial(num(i, j), x) / d;
    }
  return G;
}

StateSpace to_state_space(const TransferFunction& tf) {
  const Eigen::Index p = tf.ny(), m = tf.nu();
  if (p == 1 && m == 1)
    return controllable_canonical(tf.num(0, 0), tf.den(0, 0), tf.Ts(),
                                  "to_state_space: entry (0,0)");
  // Columns of companion blocks need ≥ (distinct denominators per column) × m blocks; with fewer
  // outputs than inputs the dual (rows, via Gᵀ) starts smaller, which leaves the staircase less
  // to remove: realise Gᵀ by columns and transpose the result (A → Aᵀ, B ↔ Cᵀ, D → Dᵀ).
  if (p < m) {
    TransferFunction::Entries num_t(static_cast<std::size_t>(m),
                                    std::vector<Polynomial>(static_cast<std::size_t>(p)));
    TransferFunction::Entries den_t = num_t;
    for (Eigen::Index i = 0; i < p; ++i)
      for (Eigen::Index j = 0; j < m; ++j) {
        num_t[static_cast<std::size_t>(j)][static_cast<std::size_t>(i)] = tf.num(i, j);
        den_t[static_cast<std::size_t>(j)][static_cast<std::size_t>(i)] = tf.den(i, j);
      }
    const StateSpace dual = to_state_space(TransferFunction(num_t, den_t, tf.Ts()));
    return StateSpace(dual.A().transpose(), dual.C().transpose(), dual.B().transpose(),
                      dual.D().transpose(), tf.Ts());
  }
  // Monic denominators; those equal to within kCommonDenominatorTol (rounding of data that means
  // them equal, e.g. from to_transfer_function) share one representative, so that the stacked
  // realisation has exactly, not nearly, dependent modes for the staircase to remove.
  struct Entry {
    Polynomial num;       // divided by the denominator's leading coefficient
    std::size_t den = 0;  // index into dens
  };
  std::vector<Polynomial> dens;
  std::vector<Entry> entries;
  for (Eigen::Index i = 0; i < p; ++i)
    for (Eigen::Index j = 0; j < m; ++j) {
      const std::string where = "to_state_space: entry " + entry_name(static_cast<std::size_t>(i),
                                                                      static_cast<std::size_t>(j));
      const Polynomial den = trim_polynomial(tf.den(i, j)), num = trim_polynomial(tf.num(i, j));
      demand(num.size() <= den.size() || (num.size() == 1 && num(0) == 0.0), where,
             "improper transfer function (numerator degree " + std::to_string(num.size() - 1) +
                 " > denominator degree " + std::to_string(den.size() - 1) + ")");
      const Polynomial monic = den / den(0);
      std::size_t k = 0;
      for (; k < dens.size(); ++k)
        if (dens[k].size() == monic.size() &&
            (dens[k] - monic).lpNorm<Eigen::Infinity>() <=
                kCommonDenominatorTol * dens[k].lpNorm<Eigen::Infinity>())
          break;
      if (k == dens.size()) dens.push_back(monic);
      entries.push_back({num / den(0), k});
    }
  // Column j: one companion block per distinct denominator in it, driven by input j, read by
  // every output i whose entry (i, j) has that denominator (a controllable single-input block).
  std::vector<Matrix> As, Bs, Cs;
  Matrix D = Matrix::Zero(p, m);
  for (Eigen::Index j = 0; j < m; ++j) {
    std::vector<std::size_t> used;
    for (Eigen::Index i = 0; i < p; ++i) {
      const std::size_t d = entries[static_cast<std::size_t>(i * m + j)].den;
      if (std::find(used.begin(), used.end(), d) == used.end()) used.push_back(d);
    }
    for (std::size_t d : used) {
      const Polynomial& a = dens[d];
      const Eigen::Index n = a.size() - 1;
      Matrix A = Matrix::Zero(n, n), B = Matrix::Zero(n, m), C = Matrix::Zero(p, n);
      if (n > 0) {
        A.row(0) = -a.tail(n).transpose();
        if (n > 1) A.bottomLeftCorner(n - 1, n - 1).setIdentity();
        B(0, j) = 1.0;
      }
      for (Eigen::Index i = 0; i < p; ++i) {
        const Entry& e = entries[static_cast<std::size_t>(i * m + j)];
        if (e.den != d) continue;
        Polynomial b = Polynomial::Zero(n + 1);
        const Eigen::Index len = std::min(e.num.size(), n + 1);
        b.tail(len) = e.num.tail(len);
        D(i, j) = b(0);
        if (n > 0) C.row(i) = (b.tail(n) - b(0) * a.tail(n)).transpose();
      }
      if (n > 0) {
        As.push_back(std::move(A));
        Bs.push_back(std::move(B));
        Cs.push_back(std::move(C));
      }
    }
  }
  Eigen::Index n = 0;
  for (const auto& A : As) n += A.rows();
  Matrix A = Matrix::Zero(n, n), B(n, m), C(p, n);
  Eigen::Index offset = 0;
  for (std::size_t k = 0; k < As.size(); ++k) {
    const Eigen::Index nk = As[k].rows();
    A.block(offset, offset, nk, nk) = As[k];
    B.middleRows(offset, nk) = Bs[k];
    C.middleCols(offset, nk) = Cs[k];
    offset += nk;
  }
  return minimal_realization(
      StateSpace(std::move(A), std::move(B), std::move(C), std::move(D), tf.Ts()));
}

TransferFunction to_transfer_function(const StateSpace& sys, double tol) {
  const Eigen::Index p = sys.ny(), m = sys.nu();
  TransferFunction::Entries num(static_cast<std::size_t>(p),
                                std::vector<Polynomial>(static_cast<std::size_t>(m)));
  TransferFunction::Entries den = num;
  for (Eigen::Index i = 0; i < p; ++i)
    for (Eigen::Index j = 0; j < m; ++j) {
      const StateSpace e = minimal_realization(
          StateSpace(sys.A(), sys.B().col(j), sys.C().row(i), sys.D().block(i, j, 1, 1), sys.Ts()),
          tol);
      const double d = e.D()(0, 0);
      const Eigen::Index n = e.nx();
      auto& nu = num[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
      auto& de = den[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
      if (n == 0) {
        nu = Polynomial::Constant(1, d);
        de = Polynomial::Ones(1);
        continue;
      }
      de = polynomial_from_roots(poles(e));
      // c adj(sI − A) b = [det(sI − A + α b c) − det(sI − A)] / α: a rank-one update of A,
      // α chosen so that α b c is as large as A (neither swamps the other)
      const Matrix bc = e.B() * e.C();
      const double scale_bc = bc.norm();
      const double alpha =
          scale_bc > 0.0 ? std::max(e.A().norm(), std::numeric_limits<double>::min()) / scale_bc
                         : 1.0;
      const StateSpace shifted(e.A() - alpha * bc, e.B(), e.C(), e.D(), sys.Ts());
      const Polynomial pz = polynomial_from_roots(poles(shifted));
      Polynomial full = d * de;
      full.tail(n) += (pz.tail(n) - de.tail(n)) / alpha;
      nu = full;
    }
  TransferFunction tf(std::move(num), std::move(den), sys.Ts());
  return p == 0 || m == 0 ? TransferFunction::gain(Matrix::Zero(p, m), sys.Ts()) : tf;
}

Matrix dc_gain(const TransferFunction& tf) {
  Matrix G(tf.ny(), tf.nu());
  for (Eigen::Index i = 0; i < tf.ny(); ++i)
    for (Eigen::Index j = 0; j < tf.nu(); ++j)
      G(i, j) = dc_gain(controllable_canonical(
          tf.num(i, j), tf.den(i, j), tf.Ts(),
          "dc_gain: entry " +
              entry_name(static_cast<std::size_t>(i), static_cast<std::size_t>(j))))(0, 0);
  return G;
}

}  // namespace maglev::lti
