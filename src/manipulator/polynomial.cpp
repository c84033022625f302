#include "manipulator/polynomial.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace maglev::manipulator {

Polynomial poly_trim(const Polynomial& p) {
  std::size_t k = 0;
  while (k + 1 < p.size() && p[k] == 0.0) ++k;
  if (p.empty()) return {0.0};
  return Polynomial(p.begin() + static_cast<long>(k), p.end());
}

Polynomial poly_multiply(const Polynomial& a, const Polynomial& b) {
  if (a.empty() || b.empty()) return {0.0};
  Polynomial c(a.size() + b.size() - 1, 0.0);
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j) c[i + j] += a[i] * b[j];
  return c;
}

Polynomial poly_add(const Polynomial& a, const Polynomial& b) {
  const std::size_t n = std::max(a.size(), b.size());
  Polynomial c(n, 0.0);
  for (std::size_t i = 0; i < a.size(); ++i) c[n - a.size() + i] += a[i];
  for (std::size_t i = 0; i < b.size(); ++i) c[n - b.size() + i] += b[i];
  return c;
}

Polynomial poly_scale(const Polynomial& a, double k) {
  Polynomial c = a;
  for (double& v : c) v *= k;
  return c;
}

std::complex<double> poly_eval(const Polynomial& p, std::complex<double> s) {
  std::complex<double> v = 0.0;
  for (double c : p) v = v * s + c;
  return v;
}

namespace {

/// p(ω₀σ) normalised to a monic-like scale: coefficient of σᵏ is c_k ω₀ᵏ.
Polynomial scaled(const Polynomial& p) {
  const std::size_t n = p.size() - 1;
  if (n == 0 || p.back() == 0.0) return p;
  const double w0 = std::pow(std::abs(p.back() / p.front()), 1.0 / static_cast<double>(n));
  Polynomial q(p.size());
  double wk = 1.0;
  for (std::size_t k = 0; k <= n; ++k) {  // k = power of s
    q[n - k] = p[n - k] * wk;
    wk *= w0;
  }
  const double m = *std::max_element(q.begin(), q.end(),
                                     [](double x, double y) { return std::abs(x) < std::abs(y); });
  for (double& v : q) v /= std::abs(m);
  return q;
}

}  // namespace

bool is_hurwitz(const Polynomial& p_in) {
  for (double c : p_in)
    if (!std::isfinite(c)) return false;
  Polynomial p = poly_trim(p_in);
  if (p.size() == 1) return p[0] != 0.0;  // a nonzero constant has no roots
  if (p[0] < 0.0) p = poly_scale(p, -1.0);
  // A necessary condition that also removes s = 0 roots: all coefficients positive.
  for (double c : p)
    if (!(c > 0.0)) return false;
  p = scaled(p);
  const std::size_t n = p.size() - 1;
  // Routh array, two rows at a time.
  std::vector<double> r0, r1;
  for (std::size_t i = 0; i <= n; i += 2) r0.push_back(p[i]);
  for (std::size_t i = 1; i <= n; i += 2) r1.push_back(p[i]);
  // A relative floor below which a first-column entry is indistinguishable from zero: the
  // entries are O(1) after scaling, rounding in each row elimination adds O(n·eps).
  const double zero_floor = 64.0 * static_cast<double>(n) * 2.220446049250313e-16;
  for (std::size_t row = 1; row <= n; ++row) {
    if (r1.empty() || !(r1[0] > zero_floor * std::max(1.0, std::abs(r0[0])))) return false;
    std::vector<double> r2(r0.size() > 0 ? r0.size() - 1 : 0, 0.0);
    for (std::size_t j = 0; j + 1 < r0.size(); ++j) {
      const double b = (j + 1 < r1.size()) ? r1[j + 1] : 0.0;
      r2[j] = r0[j + 1] - r0[0] * b / r1[0];
    }
    r0 = std::move(r1);
    r1 = std::move(r2);
  }
  return true;
}

std::vector<std::complex<double>> poly_roots(const Polynomial& p_in) {
  Polynomial p = poly_trim(p_in);
  std::vector<std::complex<double>> roots;
  while (p.size() > 1 && p.back() == 0.0) {  // roots at the origin
    roots.emplace_back(0.0, 0.0);
    p.pop_back();
  }
  const std::size_t n = p.size() - 1;
  if (n == 0) return roots;
  // Scale s = ω₀σ first so that the companion matrix of a polynomial whose roots span decades
  // (eq. 16: 30 … 8000 rad/s) is balanced.
  const double w0 = std::pow(std::abs(p.back() / p.front()), 1.0 / static_cast<double>(n));
  Polynomial q(p.size());
  double wk = 1.0;
  for (std::size_t k = 0; k <= n; ++k) {
    q[n - k] = p[n - k] * wk;
    wk *= w0;
  }
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(static_cast<long>(n), static_cast<long>(n));
  for (std::size_t j = 0; j < n; ++j) C(0, static_cast<long>(j)) = -q[j + 1] / q[0];
  for (std::size_t i = 1; i < n; ++i) C(static_cast<long>(i), static_cast<long>(i - 1)) = 1.0;
  Eigen::EigenSolver<Eigen::MatrixXd> es(C, false);
  for (long i = 0; i < es.eigenvalues().size(); ++i) roots.push_back(es.eigenvalues()(i) * w0);
  return roots;
}

}  // namespace maglev::manipulator
