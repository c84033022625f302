#include "mateq/schur.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/checks.h"
#include "mateq/detail/lapack.h"
#include "mateq/francis_qr.h"

namespace maglev::mateq {

namespace {

int to_int(Eigen::Index n) { return static_cast<int>(n); }

// Workspace per order for the drivers below, enough for the blocked steps inside them at any
// block size up to 64 (LAPACK's optimal lwork is n·(1 + nb) for dgehrd/dorghr/dgeqrf/dormqr).
constexpr int kBlockWork = 66;

// Scratch of the LAPACK drivers below, one per thread and grown on demand: a small solve calls
// them several times, and their heap allocations were a visible share of it. A call made while
// the thread's scratch is in use (a selector that itself calls ordered_schur) gets its own.
struct Scratch {
  std::vector<double> work, wr, wi;
  std::vector<lapack::Logical> sel;
};

class ScratchLease {
 public:
  ScratchLease(std::size_t n, std::size_t lwork) {
    thread_local Scratch shared;
    thread_local bool busy = false;
    if (!busy) {
      busy = true;
      busy_ = &busy;
      s_ = &shared;
    }
    if (s_->work.size() < lwork) s_->work.resize(lwork);
    if (s_->wr.size() < n) {
      s_->wr.resize(n);
      s_->wi.resize(n);
      s_->sel.resize(n);
    }
  }
  ~ScratchLease() {
    if (busy_ != nullptr) *busy_ = false;
  }
  ScratchLease(const ScratchLease&) = delete;
  ScratchLease& operator=(const ScratchLease&) = delete;
  Scratch& operator*() { return *s_; }

 private:
  Scratch own_;
  Scratch* s_ = &own_;
  bool* busy_ = nullptr;
};

}  // namespace

bool is_stable_eigenvalue(Complex lambda, TimeDomain domain) {
  return domain == TimeDomain::kContinuous ? lambda.real() < 0.0 : std::abs(lambda) < 1.0;
}

PencilEigenvalueSelector stable_pencil_selector(TimeDomain domain) {
  if (domain == TimeDomain::kContinuous) {
    // Re(α/β) < 0 ⇔ αr·β < 0 for β ≠ 0 (works whatever the sign LAPACK gives β).
    return [](double ar, double, double b) { return b != 0.0 && ar * b < 0.0; };
  }
  return [](double ar, double ai, double b) { return std::hypot(ar, ai) < std::abs(b); };
}

OrderedSchur ordered_schur(const Eigen::Ref<const Matrix>& A, TimeDomain domain) {
  return ordered_schur(A, [domain](Complex l) { return is_stable_eigenvalue(l, domain); });
}

namespace {

// dtrsen (through dtrexc) takes T in Schur canonical form, as dhseqr leaves it: each 2×2
// diagonal block a complex pair with equal diagonal entries and off-diagonal entries of opposite
// sign, a real pair split. francis_qr leaves its 2×2 blocks as they converged; each is
// standardised by LAPACK's dlanv2, its rotation applied to the rest of rows and columns k, k+1
// of T and to the columns of U (as dlahqr does when a 2×2 block deflates).
void standardise_blocks(int n, Matrix& T, Matrix& U, double* wr, double* wi) {
  for (int k = 0; k + 1 < n; ++k) {
    if (T(k + 1, k) == 0.0) continue;
    double cs = 1.0, sn = 0.0;
    lapack::dlanv2_(&T(k, k), &T(k, k + 1), &T(k + 1, k), &T(k + 1, k + 1), &wr[k], &wi[k],
                    &wr[k + 1], &wi[k + 1], &cs, &sn);
    // drot(x, y, c, s): x ← c·x + s·y, y ← c·y − s·x.
    auto rotate = [cs, sn](double& x, double& y) {
      const double t = cs * x + sn * y;
      y = cs * y - sn * x;
      x = t;
    };
    for (int j = k + 2; j < n; ++j) rotate(T(k, j), T(k + 1, j));
    for (int i = 0; i < k; ++i) rotate(T(i, k), T(i, k + 1));
    for (int i = 0; i < n; ++i) rotate(U(i, k), U(i, k + 1));
    ++k;  // the block's second row
  }
}

// The real Schur form T = Uᵀ A U and its eigenvalues (wr, wi) below kFrancisMaxOrder, where it
// is measured faster than dgees (mateq/francis_qr.h): Eigen's Householder Hessenberg reduction,
// then the double-shift QR of mateq/francis_qr.h with its reflectors accumulated into U, its
// 2×2 blocks standardised. T: in A, out its Schur form. False when the QR iteration does not
// converge (ordered_schur then takes LAPACK's dgees, as from kFrancisMaxOrder on).
bool own_real_schur(int n, Matrix& T, Matrix& U, double* wr, double* wi) {
  Eigen::HessenbergDecomposition<Matrix> hd(T);
  U = hd.matrixQ();
  T = hd.matrixH();
  if (!francis_qr(n, T.data(), wr, wi, true, nullptr, &U)) return false;
  standardise_blocks(n, T, U, wr, wi);
  return true;
}

}  // namespace

OrderedSchur ordered_schur(const Eigen::Ref<const Matrix>& A, const EigenvalueSelector& select) {
  constexpr const char* kWhere = "ordered_schur";
  demand_square(A, kWhere, "A");
  demand_finite(A, kWhere, "A");
  OrderedSchur r;
  const int n = to_int(A.rows());
  r.T = A;
  r.U.resize(n, n);
  r.eigenvalues.resize(n);
  if (n == 0) {
    r.status = Status::kSolved;
    return r;
  }
  int sdim = 0, info = 0;
  const int ld = n;
  // No workspace query: its ilaenv/lsame calls were ~5 % of a 4-state solve. kBlockWork·n covers
  // the blocked dgehrd/dorghr of every LAPACK block size up to 64 (dgees needs only 3n).
  int lwork = std::max(3 * n, kBlockWork * n);
  ScratchLease lease(static_cast<std::size_t>(n), static_cast<std::size_t>(lwork));
  Scratch& sc = *lease;
  double* wr = sc.wr.data();
  double* wi = sc.wi.data();
  double* work = sc.work.data();
  lapack::Logical* sel = sc.sel.data();
  if (n >= kFrancisMaxOrder || !own_real_schur(n, r.T, r.U, wr, wi)) {
    r.T = A;
    r.U.resize(n, n);
    lapack::dgees_("V", "N", nullptr, &n, r.T.data(), &ld, &sdim, wr, wi, r.U.data(), &ld, work,
                   &lwork, nullptr, &info, 1, 1);
    if (info != 0) {
      r.message =
          "ordered_schur: QR algorithm (dgees) did not converge, info " + std::to_string(info);
      return r;
    }
  }
  for (int j = 0; j < n; ++j) sel[j] = select(Complex(wr[j], wi[j])) ? 1 : 0;
  // A complex pair moves as one 2×2 block: select both members when either is chosen.
  for (int j = 0; j + 1 < n; ++j) {
    if (wi[j] > 0.0 && (sel[j] || sel[j + 1])) sel[j] = sel[j + 1] = 1;
  }
  int m = 0, liwork = 1, iwork = 0;
  double s = 0, sep = 0;
  lapack::dtrsen_("N", "V", sel, &n, r.T.data(), &ld, r.U.data(), &ld, wr, wi, &m, &s, &sep, work,
                  &lwork, &iwork, &liwork, &info, 1, 1);
  if (info != 0) {
    r.message = "ordered_schur: reordering (dtrsen) failed: eigenvalues too close to swap, info " +
                std::to_string(info);
    return r;
  }
  for (int j = 0; j < n; ++j) r.eigenvalues[j] = Complex(wr[j], wi[j]);
  r.selected = m;
  r.status = Status::kSolved;
  return r;
}

OrderedQZ ordered_qz(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& E,
                     TimeDomain domain) {
  return ordered_qz(A, E, stable_pencil_selector(domain));
}

OrderedQZ ordered_qz(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& E,
                     const PencilEigenvalueSelector& select, bool left_vectors) {
  constexpr const char* kWhere = "ordered_qz";
  demand_square(A, kWhere, "A");
  demand_shape(E, A.rows(), A.cols(), kWhere, "E");
  demand_finite(A, kWhere, "A");
  demand_finite(E, kWhere, "E");
  OrderedQZ r;
  const int n = to_int(A.rows());
  r.S = A;
  r.T = E;
  if (left_vectors) r.Q.resize(n, n);
  r.Z.resize(n, n);
  r.alphar.resize(n);
  r.alphai.resize(n);
  r.beta.resize(n);
  r.eigenvalues.resize(n);
  if (n == 0) {
    r.status = Status::kSolved;
    return r;
  }
  int sdim = 0, info = 0;
  const int ld = n, ldq = left_vectors ? n : 1;
  const char* jobvsl = left_vectors ? "V" : "N";
  double qdummy = 0;
  double* qdata = left_vectors ? r.Q.data() : &qdummy;
  // No workspace query (see ordered_schur): dgges needs 8n + 16, its blocked dgeqrf/dormqr/dorgqr
  // at most kBlockWork·n.
  int lwork = std::max(8 * n + 16, kBlockWork * n);
  ScratchLease lease(static_cast<std::size_t>(n), static_cast<std::size_t>(lwork));
  Scratch& sc = *lease;
  double* work = sc.work.data();
  lapack::Logical* sel = sc.sel.data();
  lapack::dgges_(jobvsl, "V", "N", nullptr, &n, r.S.data(), &ld, r.T.data(), &ld, &sdim,
                 r.alphar.data(), r.alphai.data(), r.beta.data(), qdata, &ldq, r.Z.data(), &ld,
                 work, &lwork, nullptr, &info, 1, 1, 1);
  if (info != 0) {
    r.message = "ordered_qz: QZ algorithm (dgges) failed, info " + std::to_string(info);
    return r;
  }
  for (int j = 0; j < n; ++j) sel[j] = select(r.alphar[j], r.alphai[j], r.beta[j]) ? 1 : 0;
  for (int j = 0; j + 1 < n; ++j) {
    if (r.alphai[j] > 0.0 && (sel[j] || sel[j + 1])) sel[j] = sel[j + 1] = 1;
  }
  const int ijob = 0;
  const lapack::Logical want = 1, wantq = left_vectors ? 1 : 0;
  int m = 0, liwork = 1, iwork = 0;
  double pl = 0, pr = 0, dif[2] = {0, 0};
  lapack::dtgsen_(&ijob, &wantq, &want, sel, &n, r.S.data(), &ld, r.T.data(), &ld, r.alphar.data(),
                  r.alphai.data(), r.beta.data(), qdata, &ldq, r.Z.data(), &ld, &m, &pl, &pr, dif,
                  work, &lwork, &iwork, &liwork, &info);
  if (info != 0) {
    r.message = "ordered_qz: reordering (dtgsen) failed: eigenvalues too close to swap, info " +
                std::to_string(info);
    return r;
  }
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (int j = 0; j < n; ++j) {
    r.eigenvalues[j] = r.beta[j] != 0.0 ? Complex(r.alphar[j] / r.beta[j], r.alphai[j] / r.beta[j])
                                        : Complex(kInf, 0.0);
  }
  r.selected = m;
  r.status = Status::kSolved;
  return r;
}

}  // namespace maglev::mateq
