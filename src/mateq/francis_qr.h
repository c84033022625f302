#pragma once
/// @file The implicit double-shift (Francis) QR iteration on an upper Hessenberg matrix, for
/// eigenvalues only or for a real Schur form whose transformations are applied to other matrices
/// alongside: the input and output matrices of a system (norms' σ̄ readings on the Schur form), or
/// the Schur vectors (mateq::ordered_schur).
#include "core/types.h"

namespace maglev::mateq {

/// Orders below which francis_qr is used instead of LAPACK's dhseqr (eigenvalues, the H∞ norm's
/// Schur form) and dgees (mateq::ordered_schur). Against the reference LAPACK these machines
/// link it is the faster of the two at these orders: `bench_riccati --paired=schur` times the
/// ordered Schur form against dgees + dtrsen up to order 120 (docs/mateq.md); on random
/// Hamiltonians it stays faster to order 200 and is slower at 256, where the full-width
/// reflector updates of T and the Schur vectors leave the cache; eigenvalues alone it computes
/// faster than dhseqr up to order 400, whose multishift iteration (from order 75) runs its BLAS-3
/// updates on the reference BLAS. dlahqr, the same double-shift iteration, spends about a third
/// of its time in per-step calls (dlarfg, dnrm2, dlapy2, dlamch).
inline constexpr int kFrancisMaxOrder = 200;

/// Eigenvalues (wr, wi: n each) of the n×n upper Hessenberg matrix h (column-major, leading
/// dimension n) by the implicit double-shift QR iteration (Francis 1961; Golub & Van Loan,
/// "Matrix Computations", 4th ed., Alg. 7.5.1 and 7.5.2), with the deflation test of Ahues &
/// Tisseur (LAPACK Working Note 122, 1997: a subdiagonal entry is negligible when it is small
/// against the 2×2 block it couples, which keeps small eigenvalues to high relative accuracy),
/// the search for two consecutive small subdiagonals to start a sweep, and exceptional shifts
/// every 10 sweeps without deflation (Wilkinson's ad hoc shifts), at most 30·max(10, n) sweeps.
///
/// `schur` false: only the active window is updated (eigenvalues only; h is overwritten).
/// `schur` true: h becomes a real Schur form T = Zᵀ h Z (quasi-upper-triangular, its 2×2
/// diagonal blocks those of complex pairs or of real pairs left unsplit, not standardised; the
/// entries below the subdiagonal zero, the subdiagonal zero outside the 2×2 blocks), and each
/// reflector is also applied to `rows` (n×k: rows ← Zᵀ rows) and `cols` (k×n: cols ← cols Z)
/// when they are not null.
///
/// Eigenvalues of a 2×2 block by the standardisation formulas of LAPACK's dlanv2 (Anderson 1992).
/// False when the iteration did not converge.
bool francis_qr(int n, double* h, double* wr, double* wi, bool schur, Matrix* rows = nullptr,
                Matrix* cols = nullptr);

}  // namespace maglev::mateq
