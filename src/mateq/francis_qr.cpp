#include "mateq/francis_qr.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace maglev::mateq {
namespace {

constexpr double kUlp = std::numeric_limits<double>::epsilon();
constexpr double kSafeMin = std::numeric_limits<double>::min();
// Exceptional shifts: every kExceptionalEvery sweeps without a deflation, from the bottom and
// the top of the active window in turn, with Wilkinson's coefficients (as EISPACK's hqr and
// LAPACK's dlahqr).
constexpr int kExceptionalEvery = 10;
constexpr double kExceptionalDiagonal = 0.75;
constexpr double kExceptionalOffDiagonal = -0.4375;

// P = I − τ w wᵀ, w = (1, v1, v2), with P x = (β, 0, 0) (Golub & Van Loan, Alg. 5.1.1, with
// β = −sign(x0)‖x‖ so that x0 − β does not cancel). τ = 0 (P = I) when x1 = x2 = 0. Two
// divisions: x is rescaled (by a power of 2, exactly) only when its squares could over- or
// underflow.
struct Reflector {
  double v1 = 0.0, v2 = 0.0, tau = 0.0, beta = 0.0;
};

constexpr double kSquareSafeHigh = 0x1p+500, kSquareSafeLow = 0x1p-500;

Reflector householder(double x0, double x1, double x2) {
  if (x1 == 0.0 && x2 == 0.0) return {0.0, 0.0, 0.0, x0};
  const double s = std::max({std::abs(x0), std::abs(x1), std::abs(x2)});
  double scale = 1.0;
  if (s > kSquareSafeHigh || s < kSquareSafeLow) {
    scale = std::ldexp(1.0, std::ilogb(s));
    const double inv = 1.0 / scale;  // a power of 2: exact
    x0 *= inv, x1 *= inv, x2 *= inv;
  }
  const double norm = std::sqrt(x0 * x0 + x1 * x1 + x2 * x2);
  const double b = x0 >= 0.0 ? -norm : norm;
  const double inv_d = 1.0 / (x0 - b);
  return {x1 * inv_d, x2 * inv_d, (b - x0) / b, b * scale};
}

// The eigenvalues of [a b; c d] as dlanv2's standardisation gives them (real pair: the larger
// in modulus from p ± √(p² + bc), the other from the product, so neither cancels; complex pair:
// (a + d)/2 ± j√−(p² + bc)), with p = (a − d)/2 and the discriminant scaled against overflow.
void eigenvalues_2x2(double a, double b, double c, double d, double* wr, double* wi) {
  wi[0] = wi[1] = 0.0;
  if (c == 0.0 || b == 0.0) {
    wr[0] = a;
    wr[1] = d;
    return;
  }
  const double p = 0.5 * (a - d);
  const double bcmax = std::max(std::abs(b), std::abs(c));
  const double bcmis =
      std::min(std::abs(b), std::abs(c)) * std::copysign(1.0, b) * std::copysign(1.0, c);
  const double scale = std::max(std::abs(p), bcmax);
  const double z = (p / scale) * p + (bcmax / scale) * bcmis;
  if (z >= 4.0 * kUlp) {
    const double zz = p + std::copysign(std::sqrt(scale) * std::sqrt(z), p);
    wr[0] = d + zz;
    wr[1] = d - (bcmax / zz) * bcmis;
    return;
  }
  const double mid = 0.5 * (a + d);
  const double delta = std::sqrt(scale) * std::sqrt(std::abs(z));
  if (z >= 0.0) {
    wr[0] = mid + delta;
    wr[1] = mid - delta;
    return;
  }
  wr[0] = wr[1] = mid;
  wi[0] = delta;
  wi[1] = -delta;
}

// The active window [l, i] of the iteration and the column-major matrix it works on.
class FrancisIteration {
 public:
  FrancisIteration(int n, double* h, bool schur, Matrix* rows, Matrix* cols)
      : n_(n), h_(h), schur_(schur), rows_(rows), cols_(cols), smlnum_(kSafeMin * (n / kUlp)) {}

  bool run(double* wr, double* wi) {
    for (int j = 0; j + 2 < n_; ++j) {
      H(j + 2, j) = 0.0;
      if (j + 3 < n_) H(j + 3, j) = 0.0;
    }
    const int itmax = 30 * std::max(10, n_);
    int sweeps_without_deflation = 0;
    int i = n_ - 1;
    while (i >= 0) {
      int l = 0;
      bool converged = false;
      for (int its = 0; its <= itmax; ++its) {
        l = negligible_subdiagonal(l, i);
        if (l > 0) H(l, l - 1) = 0.0;
        if (l >= i - 1) {
          converged = true;
          break;
        }
        ++sweeps_without_deflation;
        sweep(l, i, sweeps_without_deflation);
      }
      if (!converged) return false;
      if (l == i) {
        wr[i] = H(i, i);
        wi[i] = 0.0;
      } else {
        double r[2], m[2];
        eigenvalues_2x2(H(i - 1, i - 1), H(i - 1, i), H(i, i - 1), H(i, i), r, m);
        wr[i - 1] = r[0];
        wi[i - 1] = m[0];
        wr[i] = r[1];
        wi[i] = m[1];
      }
      sweeps_without_deflation = 0;
      i = l - 1;
    }
    return true;
  }

 private:
  double& H(int i, int j) { return h_[i + static_cast<std::ptrdiff_t>(j) * n_]; }

  // The largest k in (l, i] whose subdiagonal entry H(k, k−1) is negligible (Ahues & Tisseur's
  // test against the 2×2 block it couples), or l when there is none.
  int negligible_subdiagonal(int l, int i) {
    for (int k = i; k > l; --k) {
      const double sub = std::abs(H(k, k - 1));
      if (sub <= smlnum_) return k;
      double tst = std::abs(H(k - 1, k - 1)) + std::abs(H(k, k));
      if (tst == 0.0) {
        if (k - 2 >= l) tst += std::abs(H(k - 1, k - 2));
        if (k + 1 <= i) tst += std::abs(H(k + 1, k));
      }
      if (sub <= kUlp * tst) {
        const double ab = std::max(sub, std::abs(H(k - 1, k)));
        const double ba = std::min(sub, std::abs(H(k - 1, k)));
        const double diff = std::abs(H(k - 1, k - 1) - H(k, k));
        const double aa = std::max(std::abs(H(k, k)), diff);
        const double bb = std::min(std::abs(H(k, k)), diff);
        const double s = aa + ab;
        if (ba * (ab / s) <= std::max(smlnum_, kUlp * (bb * (aa / s)))) return k;
      }
    }
    return l;
  }

  // The two shifts: the eigenvalues of the trailing 2×2 block (a real pair replaced by the one
  // nearer H(i, i), twice), or exceptional ones.
  void shifts(int l, int i, int sweeps, double& r1, double& i1, double& r2, double& i2) {
    double h11, h12, h21, h22;
    if (sweeps % (2 * kExceptionalEvery) == 0) {
      const double s = std::abs(H(i, i - 1)) + std::abs(H(i - 1, i - 2));
      h11 = kExceptionalDiagonal * s + H(i, i);
      h12 = kExceptionalOffDiagonal * s;
      h21 = s;
      h22 = h11;
    } else if (sweeps % kExceptionalEvery == 0) {
      const double s = std::abs(H(l + 1, l)) + std::abs(H(l + 2, l + 1));
      h11 = kExceptionalDiagonal * s + H(l, l);
      h12 = kExceptionalOffDiagonal * s;
      h21 = s;
      h22 = h11;
    } else {
      h11 = H(i - 1, i - 1);
      h21 = H(i, i - 1);
      h12 = H(i - 1, i);
      h22 = H(i, i);
    }
    const double s = std::abs(h11) + std::abs(h12) + std::abs(h21) + std::abs(h22);
    r1 = i1 = r2 = i2 = 0.0;
    if (s == 0.0) return;
    const double inv = 1.0 / s;
    h11 *= inv, h21 *= inv, h12 *= inv, h22 *= inv;
    const double tr = 0.5 * (h11 + h22);
    const double det = (h11 - tr) * (h22 - tr) - h12 * h21;
    const double rtdisc = std::sqrt(std::abs(det));
    if (det >= 0.0) {
      r1 = r2 = tr * s;
      i1 = rtdisc * s;
      i2 = -i1;
      return;
    }
    const double a = tr + rtdisc, b = tr - rtdisc;
    r1 = r2 = (std::abs(a - h22) <= std::abs(b - h22) ? a : b) * s;
  }

  // One double-shift sweep on the window [l, i]: the first column of (H − σ₁)(H − σ₂) from the
  // lowest row m where two consecutive small subdiagonals let the bulge start, then the chase.
  void sweep(int l, int i, int sweeps) {
    double r1, i1, r2, i2;
    shifts(l, i, sweeps, r1, i1, r2, i2);
    double v0 = 0.0, v1 = 0.0, v2 = 0.0;
    int m = i - 2;
    for (; m >= l; --m) {
      const double hmm = H(m, m);
      // Scaled by reciprocals (two divisions a row; the scale only guards against overflow).
      const double inv = 1.0 / (std::abs(hmm - r2) + std::abs(i2) + std::abs(H(m + 1, m)));
      const double h21s = H(m + 1, m) * inv;
      v0 = h21s * H(m, m + 1) + (hmm - r1) * ((hmm - r2) * inv) - i1 * (i2 * inv);
      v1 = h21s * (hmm + H(m + 1, m + 1) - r1 - r2);
      v2 = h21s * H(m + 2, m + 1);
      const double inv_v = 1.0 / (std::abs(v0) + std::abs(v1) + std::abs(v2));
      v0 *= inv_v, v1 *= inv_v, v2 *= inv_v;
      if (m == l) break;
      const double h00 = std::abs(H(m, m - 1)) * (std::abs(v1) + std::abs(v2));
      const double h01 =
          std::abs(v0) * (std::abs(H(m - 1, m - 1)) + std::abs(hmm) + std::abs(H(m + 1, m + 1)));
      if (h00 <= kUlp * h01) break;
    }
    const int first = schur_ ? 0 : l, last = schur_ ? n_ - 1 : i;
    for (int k = m; k < i; ++k) {
      const bool three = k + 2 <= i;
      if (k > m) {
        v0 = H(k, k - 1);
        v1 = H(k + 1, k - 1);
        v2 = three ? H(k + 2, k - 1) : 0.0;
      }
      const Reflector r = householder(v0, v1, v2);
      if (k > m) {
        H(k, k - 1) = r.beta;
        H(k + 1, k - 1) = 0.0;
        if (three) H(k + 2, k - 1) = 0.0;
      } else if (m > l) {
        // H(k, k−1) is −H(k, k−1) in exact arithmetic; this form stays right when v1, v2
        // underflow (as dlahqr).
        H(k, k - 1) *= 1.0 - r.tau;
      }
      if (r.tau == 0.0) continue;
      apply(r, k, three, std::min(k + 3, i), first, last);
    }
  }

  // P from the left on rows k … k+2 (columns k … last) and from the right on columns k … k+2
  // (rows first … bottom), and to the rows of rows_ and the columns of cols_.
  void apply(const Reflector& r, int k, bool three, int bottom, int first, int last) {
    const double t1 = r.tau, t2 = r.tau * r.v1, t3 = r.tau * r.v2;
    if (three) {
      for (int j = k; j <= last; ++j) {
        const double sum = H(k, j) + r.v1 * H(k + 1, j) + r.v2 * H(k + 2, j);
        H(k, j) -= sum * t1;
        H(k + 1, j) -= sum * t2;
        H(k + 2, j) -= sum * t3;
      }
      // Three distinct columns: no aliasing, so the loop vectorises.
      double* __restrict c0 = &H(0, k);
      double* __restrict c1 = c0 + n_;
      double* __restrict c2 = c1 + n_;
      for (int j = first; j <= bottom; ++j) {
        const double sum = c0[j] + r.v1 * c1[j] + r.v2 * c2[j];
        c0[j] -= sum * t1;
        c1[j] -= sum * t2;
        c2[j] -= sum * t3;
      }
      if (rows_ != nullptr) {
        Matrix& R = *rows_;
        for (Eigen::Index j = 0; j < R.cols(); ++j) {
          const double sum = R(k, j) + r.v1 * R(k + 1, j) + r.v2 * R(k + 2, j);
          R(k, j) -= sum * t1;
          R(k + 1, j) -= sum * t2;
          R(k + 2, j) -= sum * t3;
        }
      }
      if (cols_ != nullptr) {
        Matrix& C = *cols_;
        for (Eigen::Index j = 0; j < C.rows(); ++j) {
          const double sum = C(j, k) + r.v1 * C(j, k + 1) + r.v2 * C(j, k + 2);
          C(j, k) -= sum * t1;
          C(j, k + 1) -= sum * t2;
          C(j, k + 2) -= sum * t3;
        }
      }
      return;
    }
    for (int j = k; j <= last; ++j) {
      const double sum = H(k, j) + r.v1 * H(k + 1, j);
      H(k, j) -= sum * t1;
      H(k + 1, j) -= sum * t2;
    }
    double* __restrict c0 = &H(0, k);
    double* __restrict c1 = c0 + n_;
    for (int j = first; j <= bottom; ++j) {
      const double sum = c0[j] + r.v1 * c1[j];
      c0[j] -= sum * t1;
      c1[j] -= sum * t2;
    }
    if (rows_ != nullptr) {
      Matrix& R = *rows_;
      for (Eigen::Index j = 0; j < R.cols(); ++j) {
        const double sum = R(k, j) + r.v1 * R(k + 1, j);
        R(k, j) -= sum * t1;
        R(k + 1, j) -= sum * t2;
      }
    }
    if (cols_ != nullptr) {
      Matrix& C = *cols_;
      for (Eigen::Index j = 0; j < C.rows(); ++j) {
        const double sum = C(j, k) + r.v1 * C(j, k + 1);
        C(j, k) -= sum * t1;
        C(j, k + 1) -= sum * t2;
      }
    }
  }

  const int n_;
  double* const h_;
  const bool schur_;
  Matrix* const rows_;
  Matrix* const cols_;
  const double smlnum_;
};

}  // namespace

bool francis_qr(int n, double* h, double* wr, double* wi, bool schur, Matrix* rows, Matrix* cols) {
  if (n == 0) return true;
  return FrancisIteration(n, h, schur, rows, cols).run(wr, wi);
}

}  // namespace maglev::mateq
