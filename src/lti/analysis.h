#pragma once
/// @file Structural and stability analysis of a state-space system: poles, stability, DC gain,
/// controllability/observability by the orthogonal staircase form, minimal realisation, and the
/// diagonal similarity scaling (balancing) that the other algorithms apply first.
#include "core/types.h"
#include "lti/state_space.h"

namespace maglev::lti {

/// Default relative rank tolerance of the staircase forms. SLICOT TB01UD's n²·ε is the
/// rounding of one reduction; the two reductions of minimal_realization compound it (measured
/// ~300ε on random 11-state systems), so we use 1e-10: far above that noise, still far below
/// any mode that is controllable or observable in practice (MATLAB's minreal uses √ε ≈ 1.5e-8).
inline constexpr double kDefaultRankTolerance = 1e-10;

/// The poles: the eigenvalues of A (after a diagonal similarity balancing of A, which leaves them
/// unchanged but improves their accuracy; Parlett & Reinsch 1969). Order: as the QR algorithm
/// returns them.
ComplexVector poles(const StateSpace& sys);

/// Asymptotic stability with an optional margin ≥ 0:
///   continuous: max Re(λ) < −margin;   discrete: max |λ| < 1 − margin.
/// A system without states is stable. InvalidInput if margin is negative or not finite (or ≥ 1
/// for a discrete system).
bool is_stable(const StateSpace& sys, double margin = 0.0);

/// The largest real part (continuous) or modulus (discrete) of the poles; −Inf (continuous) or 0
/// (discrete) for a system without states.
double spectral_abscissa(const StateSpace& sys);

/// The steady-state gain G(0) = D − C A⁻¹ B (continuous) or G(1) = D + C (I − A)⁻¹ B (discrete).
/// Where an entry has a pole at s = 0 (z = 1) in its own minimal realisation the entry is +Inf
/// (as MATLAB/Octave `dcgain`); a pole there that cancels (uncontrollable or unobservable) does
/// not make the gain infinite.
Matrix dc_gain(const StateSpace& sys);

/// The state balancing of every layer (mateq's Hamiltonian-structured scaling aside): a diagonal
/// similarity x = T x̃, T = diag(t) with t_i powers of 2 (exact in floating point, so the transfer
/// function and the eigenvalues are unchanged), that makes, for every state i, the 1-norms of
/// column i of [A; C] and row i of [A B] (diagonal excluded) about equal, so that the eigenvalue
/// problems and solves built from the system are better conditioned. Osborne's iteration with radix
/// 2 as in LAPACK's dgebal and SLICOT's TB01ID (Parlett & Reinsch, Numer. Math. 13 (1969) 293–304):
/// a step is taken only when it lowers the two norms' sum by 5 %, at most 100 sweeps, |log2 t_i| ≤
/// 256. Ã = T⁻¹AT, B̃ = T⁻¹B, C̃ = CT.
struct BalancedStates {
  Matrix A, B, C;
  Vector scaling;  ///< t: original x = diag(t) · balanced x
};
BalancedStates balance_states(const Matrix& A, const Matrix& B, const Matrix& C);
/// The same into `out`, whose storage is reused when the shapes repeat.
void balance_states(const Matrix& A, const Matrix& B, const Matrix& C, BalancedStates& out);
/// t alone.
Vector balancing_scaling(const Matrix& A, const Matrix& B, const Matrix& C);

/// balance_states of the system's (A, B, C), with D and Ts kept.
struct BalancedSystem {
  StateSpace sys;
  Vector scaling;  ///< t: original x = diag(t) · balanced x
};
BalancedSystem balance(const StateSpace& sys);

/// The controllability staircase form (Van Dooren 1981; Varga 1981, "Numerically stable algorithm
/// for standard controllability form determination", Electron. Lett. 17): an orthogonal Q with
///   Qᵀ A Q = [A_c  *  ; 0  A_u],  Qᵀ B = [B_c; 0],  C Q = [C_c  C_u],
/// where (A_c, B_c) is controllable with dimension `dim`. The rank decisions use singular values
/// with tolerance `tol` (≤ 0: kDefaultRankTolerance·max(‖A‖_F, ‖B‖_F)).
struct StaircaseForm {
  Matrix A, B, C;      ///< Qᵀ A Q, Qᵀ B, C Q
  Matrix Q;            ///< orthogonal transformation, original x = Q x̃
  Eigen::Index dim{};  ///< dimension of the controllable part (leading block)
};
StaircaseForm controllability_staircase(const StateSpace& sys, double tol = 0.0);

/// Dimension of the controllable subspace of (A, B) (staircase, see above).
Eigen::Index controllable_dimension(const StateSpace& sys, double tol = 0.0);
/// Dimension of the observable subspace of (C, A) (staircase on the dual system).
Eigen::Index observable_dimension(const StateSpace& sys, double tol = 0.0);
bool is_controllable(const StateSpace& sys, double tol = 0.0);
bool is_observable(const StateSpace& sys, double tol = 0.0);

/// A minimal realisation with the same transfer function: balance, remove the uncontrollable part
/// (controllability staircase), then the unobservable part (staircase on the dual). The result is
/// in the orthogonally transformed coordinates of the staircase forms.
/// Reference: Varga 1981; SLICOT TB01PD does the same reduction.
StateSpace minimal_realization(const StateSpace& sys, double tol = 0.0);

}  // namespace maglev::lti
