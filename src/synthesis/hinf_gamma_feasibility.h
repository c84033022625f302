#pragma once
/// @file Step 4 of H∞ synthesis: the feasibility test at one γ, and step 5, the central
/// controller at a feasible γ. Both work on a normalised plant (synthesis/hinf_normalization.h:
/// D12 = [0; I], D21 = [0 I], D22 = 0) and allow D11 ≠ 0.
///
/// With D1• = [D11 D12], D•1 = [D11; D21], B = [B1 B2], C = [C1; C2] and
///   R = D1•ᵀD1• − diag(γ²I, 0),   R̃ = D•1 D•1ᵀ − diag(γ²I, 0),
/// X solves  AᵀX + XA − (XB + C1ᵀD1•) R⁻¹ (BᵀX + D1•ᵀC1) + C1ᵀC1 = 0   (stabilising)
/// Y solves  AY + YAᵀ − (YCᵀ + B1D•1ᵀ) R̃⁻¹ (CY + D•1B1ᵀ) + B1B1ᵀ = 0  (stabilising),
/// i.e. X = Ric(H∞), Y = Ric(J∞) of Zhou, Doyle & Glover (1996) §17.1. A stabilising controller
/// with ‖F_l(P, K)‖∞ < γ exists if and only if
///   (a) γ > max(σ̄[D1111 D1112], σ̄[D1111ᵀ D1121ᵀ])   (the Parrott bound),
///   (b) H∞ has no eigenvalue on the imaginary axis and a stabilising X exists, X ⪰ 0,
///   (c) the same for J∞ and Y ⪰ 0,
///   (d) ρ(XY) < γ².
/// Reference: Glover & Doyle, Systems & Control Letters 11 (1988) 167–172, Theorem 3; Zhou,
/// Doyle & Glover (1996) Theorem 17.1; Doyle, Glover, Khargonekar & Francis, IEEE TAC 34 (1989).
#include <optional>
#include <string>

#include "core/types.h"
#include "lti/state_space.h"
#include "synthesis/generalized_plant.h"

namespace maglev::synthesis {

/// Which of (a)–(d) a γ fails.
enum class GammaFailure {
  kNone,
  kParrott,       ///< (a) γ at or below the Parrott bound (R or R̃ has the wrong inertia)
  kXHamiltonian,  ///< (b) H∞ has imaginary-axis eigenvalues or no stabilising X
  kXIndefinite,   ///< (b) X is not positive semidefinite
  kYHamiltonian,  ///< (c) J∞ has imaginary-axis eigenvalues or no stabilising Y
  kYIndefinite,   ///< (c) Y is not positive semidefinite
  kCoupling,      ///< (d) ρ(XY) ≥ γ²
};

std::string_view to_string(GammaFailure f);

struct GammaTest {
  double gamma = 0.0;
  GammaFailure failure = GammaFailure::kNone;
  std::string message;
  Matrix X, Y;  ///< when (b)/(c) passed
  /// X = X2 X1⁻¹ with H∞ [X1; X2] = [X1; X2] TX (stable Schur block), Y = Y2 Y1⁻¹.
  Matrix X1, X2, TX, Y1, Y2;
  Matrix Ft;  ///< F·X1 = −R⁻¹(D1•ᵀC1 X1 + BᵀX2), (nw + nu)×n
  Matrix Lt;  ///< Y1ᵀ·L = −(Y1ᵀB1D•1ᵀ + Y2ᵀCᵀ)R̃⁻¹, n×(nz + ny)
  /// ρ(XY)/γ² when X and Y exist (the coupling margin, < 1 when feasible), else NaN.
  double coupling = std::numeric_limits<double>::quiet_NaN();
  /// Smooth signed indicators of (b) and (c), positive where the condition holds, for the
  /// secant steps of the γ-iteration (NaN where not computed):
  ///   *_axis: signed distance² of the Hamiltonian's spectrum to the axis (hinf_riccati.h);
  ///   *_psd: 1/λ_max(X) when X ⪰ 0, 1/λ_min(X) < 0 otherwise — X loses definiteness by an
  ///   eigenvalue passing through infinity, so its reciprocal crosses zero linearly.
  double x_axis = std::numeric_limits<double>::quiet_NaN();
  double x_psd = std::numeric_limits<double>::quiet_NaN();
  double y_axis = std::numeric_limits<double>::quiet_NaN();
  double y_psd = std::numeric_limits<double>::quiet_NaN();
  bool feasible() const { return failure == GammaFailure::kNone; }
};

/// The indicator of `failure`'s condition at `t`, signed positive where it holds (coupling:
/// γ²/ρ(XY) − 1, nearly linear in log γ next to a coupling-bound optimum); NaN when `t` did not
/// get that far or for kParrott/kNone.
double indicator(const GammaTest& t, GammaFailure failure);

/// max(σ̄[D1111 D1112], σ̄[D1111ᵀ D1121ᵀ]) for a normalised plant: no γ at or below it is
/// feasible. Zhou, Doyle & Glover (1996) Theorem 17.1 (the Parrott condition).
double parrott_bound(const GeneralizedPlant& normalized);

/// Conditions (a)–(d) at γ on a normalised plant; stops at the first that fails.
GammaTest test_gamma(const GeneralizedPlant& normalized, double gamma);

/// The same with the plant's Parrott bound given (parrott_bound(normalized)): a γ-iteration
/// computes it once for all its tests.
GammaTest test_gamma(const GeneralizedPlant& normalized, double gamma, double parrott);

/// The central controller (Q = 0) of Zhou, Doyle & Glover (1996) Theorem 17.1 at a γ that passed
/// test_gamma. With Z = (I − γ⁻²YX)⁻¹, F = [F11; F12; F2], L = [L11 L12 L2] partitioned as
/// (nw − ny, ny, nu) rows and (nz − nu, nu, ny) columns:
///   D̂11 = −D1121 D1111ᵀ(γ²I − D1111 D1111ᵀ)⁻¹ D1112 − D1122,
///   B̂1 = −Z L2 + Z (B2 + L12) D̂11,  Ĉ1 = F2 − D̂11 (C2 + F12),
///   Â = A + B F − B̂1 (C2 + F12),
///   K = [Â B̂1; Ĉ1 D̂11]   (u = K y).
/// Evaluated without X or Y (Safonov, Limebeer & Chiang 1989, §4, the idea of the descriptor
/// formulas): in the controller coordinates x̂ = X1 η, with E = Y1ᵀX1 − γ⁻²Y2ᵀX2 (so that
/// Z = X1 E⁻¹ Y1ᵀ), A X1 + B F X1 = X1 TX (the Hamiltonian's invariance) and
/// M = −L̃2 + (Y1ᵀB2 + L̃12) D̂11, N = C2 X1 + F̃12:
///   Ak = TX − E⁻¹ M N,  Bk = E⁻¹ M,  Ck = F̃2 − D̂11 N,  Dk = D̂11.
/// X1 becomes singular as γ approaches a γ where X blows up; E stays regular until
/// ρ(XY) = γ², so the controller keeps its accuracy next to the optimum.
lti::StateSpace central_controller(const GeneralizedPlant& normalized, const GammaTest& test);

/// The same central controller in the plant's own coordinates, from F = F̃X1⁻¹, L = Y1⁻ᵀL̃ and
/// Z = (I − γ⁻²YX)⁻¹ as the formulas above read (Zhou, Doyle & Glover 1996, Theorem 17.1).
/// The descriptor evaluation of central_controller loses accuracy when X1 and Y1 are both badly
/// conditioned while Z is not (X and Y large far above the optimum, strongly unstable plants:
/// E = Y1ᵀX1 − γ⁻²Y2ᵀX2 then carries cond(X1)·cond(Y1)); this one loses it when Z does (ρ(XY)
/// → γ²) or X1 is singular (X blowing up). nullopt when X1, Y1 or I − γ⁻²YX is singular to
/// working precision. The synthesis tries this one when the other fails its certificate.
std::optional<lti::StateSpace> central_controller_explicit(const GeneralizedPlant& normalized,
                                                           const GammaTest& test);

/// The explicit central controller with its near-infinite poles residualised (singular
/// perturbation). As a descriptor system E ẋ = (E(A + BF) − M(C2 + F12)) x + M y,
/// u = (F2 − D̂11(C2 + F12)) x + D̂11 y with E = I − γ⁻²YX = Z⁻¹ and M = −L2 + (B2 + L12)D̂11, its
/// poles near infinity are E's small singular values: as ρ(XY) → γ², E becomes singular and the
/// controller's fastest pole runs off to −∞ (Zhou, Doyle & Glover 1996, §17.3: at the optimum the
/// central controller drops order). With E = UΣVᵀ, the directions whose σ_i ≤ threshold·σ_max
/// are taken as infinitely fast (Σ2 = 0) and their equations solved algebraically
/// (Kokotović, Khalil & O'Reilly 1986, §2.1): a controller k states smaller with a changed D term.
/// nullopt when no singular value lies below the threshold (or all do), when X1 or Y1 is
/// singular to working precision, or when the fast block of the transformed Ad is.
std::optional<lti::StateSpace> central_controller_residualized(const GeneralizedPlant& normalized,
                                                               const GammaTest& test,
                                                               double relative_threshold);

}  // namespace maglev::synthesis
