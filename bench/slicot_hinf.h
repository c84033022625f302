#pragma once
// SLICOT's H∞ routines for the benchmark and the cross-check (Fortran, column-major, all
// arguments by reference): SB10AD (γ-iteration, JOB = 1 bisection) and SB10FD (fixed γ).
#include <algorithm>
#include <vector>

#include "core/types.h"
#include "synthesis/generalized_plant.h"

extern "C" {
void sb10ad_(const int* job, const int* n, const int* m, const int* np, const int* ncon,
             const int* nmeas, double* gamma, const double* a, const int* lda, const double* b,
             const int* ldb, const double* c, const int* ldc, const double* d, const int* ldd,
             double* ak, const int* ldak, double* bk, const int* ldbk, double* ck, const int* ldck,
             double* dk, const int* lddk, double* ac, const int* ldac, double* bc, const int* ldbc,
             double* cc, const int* ldcc, double* dc, const int* lddc, double* rcond,
             const double* gtol, const double* actol, int* iwork, const int* liwork, double* dwork,
             const int* ldwork, int* bwork, const int* lbwork, int* info);
void sb10fd_(const int* n, const int* m, const int* np, const int* ncon, const int* nmeas,
             const double* gamma, const double* a, const int* lda, const double* b, const int* ldb,
             const double* c, const int* ldc, const double* d, const int* ldd, double* ak,
             const int* ldak, double* bk, const int* ldbk, double* ck, const int* ldck, double* dk,
             const int* lddk, double* rcond, const double* tol, int* iwork, double* dwork,
             const int* ldwork, int* bwork, int* info);
}

namespace maglev::bench {

struct SlicotController {
  int info = -1;
  double gamma = 0.0;
  Matrix Ak, Bk, Ck, Dk;
};

// Workspace generous enough for both routines (their documented minima are below it).
inline int slicot_ldwork(int n, int m, int np) {
  const int q = std::max(m, np);
  return 2 * q * (3 * q + 2 * n) + (n + q) * (n + q + 6) + 2 * n * (n + 2 * q) + 4 * q * q +
         3 * n * n + 2 * n * q + 10 * n * n + 12 * n + 5 + q * (3 * n + 3 * q + 4 * q + n) +
         2 * m * m + np * np + 2 * m * n + m * np + 2 * n * np + 4 * n * n + 10 * n + 1000 + n * m +
         np * (n + m) + 2 * n * n + n * (m + np);
}

struct SlicotWork {
  std::vector<double> dwork;
  std::vector<int> iwork, bwork;
  Matrix Ak, Bk, Ck, Dk, Ac, Bc, Cc, Dc;
};

// SB10AD, JOB = 1 (bisection from `gamma0` down until the closed loop loses stability), GTOL
// absolute, ACTOL = 0.
inline SlicotController sb10ad(const synthesis::GeneralizedPlant& P, double gamma0, double gtol,
                               SlicotWork& w) {
  const int n = static_cast<int>(P.nx()), m = static_cast<int>(P.system().nu()),
            np = static_cast<int>(P.system().ny()), ncon = static_cast<int>(P.nu()),
            nmeas = static_cast<int>(P.ny());
  const int job = 1, ldwork = slicot_ldwork(n, m, np);
  const int liwork = std::max(2 * std::max({n, m, np}), n * n) + 10, lbwork = 2 * n;
  w.dwork.resize(static_cast<std::size_t>(ldwork));
  w.iwork.resize(static_cast<std::size_t>(liwork));
  w.bwork.resize(static_cast<std::size_t>(std::max(lbwork, 1)));
  w.Ak.resize(n, n), w.Bk.resize(n, nmeas), w.Ck.resize(ncon, n), w.Dk.resize(ncon, nmeas);
  const int m1 = m - ncon, np1 = np - nmeas;
  w.Ac.resize(2 * n, 2 * n), w.Bc.resize(2 * n, m1), w.Cc.resize(np1, 2 * n), w.Dc.resize(np1, m1);
  const Matrix& A = P.A();
  const Matrix& B = P.system().B();
  const Matrix& C = P.system().C();
  const Matrix& D = P.system().D();
  const int lda = std::max(1, n), ldc = std::max(1, np), ldk = std::max(1, ncon),
            ldac = std::max(1, 2 * n), ldcc = std::max(1, np1);
  double rcond[4];
  const double actol = 0.0;
  SlicotController r;
  r.gamma = gamma0;
  sb10ad_(&job, &n, &m, &np, &ncon, &nmeas, &r.gamma, A.data(), &lda, B.data(), &lda, C.data(),
          &ldc, D.data(), &ldc, w.Ak.data(), &lda, w.Bk.data(), &lda, w.Ck.data(), &ldk,
          w.Dk.data(), &ldk, w.Ac.data(), &ldac, w.Bc.data(), &ldac, w.Cc.data(), &ldcc,
          w.Dc.data(), &ldcc, rcond, &gtol, &actol, w.iwork.data(), &liwork, w.dwork.data(),
          &ldwork, w.bwork.data(), &lbwork, &r.info);
  r.Ak = w.Ak, r.Bk = w.Bk, r.Ck = w.Ck, r.Dk = w.Dk;
  return r;
}

// SB10FD at a fixed γ (TOL = default).
inline SlicotController sb10fd(const synthesis::GeneralizedPlant& P, double gamma, SlicotWork& w) {
  const int n = static_cast<int>(P.nx()), m = static_cast<int>(P.system().nu()),
            np = static_cast<int>(P.system().ny()), ncon = static_cast<int>(P.nu()),
            nmeas = static_cast<int>(P.ny());
  const int ldwork = slicot_ldwork(n, m, np);
  w.dwork.resize(static_cast<std::size_t>(ldwork));
  w.iwork.resize(static_cast<std::size_t>(std::max(2 * std::max({n, m, np}), n * n) + 10));
  w.bwork.resize(static_cast<std::size_t>(std::max(2 * n, 1)));
  SlicotController r;
  r.gamma = gamma;
  r.Ak.resize(n, n), r.Bk.resize(n, nmeas), r.Ck.resize(ncon, n), r.Dk.resize(ncon, nmeas);
  const int lda = std::max(1, n), ldc = std::max(1, np), ldk = std::max(1, ncon);
  double rcond[4];
  const double tol = 0.0;
  sb10fd_(&n, &m, &np, &ncon, &nmeas, &gamma, P.A().data(), &lda, P.system().B().data(), &lda,
          P.system().C().data(), &ldc, P.system().D().data(), &ldc, r.Ak.data(), &lda, r.Bk.data(),
          &lda, r.Ck.data(), &ldk, r.Dk.data(), &ldk, rcond, &tol, w.iwork.data(), w.dwork.data(),
          &ldwork, w.bwork.data(), &r.info);
  return r;
}

}  // namespace maglev::bench
