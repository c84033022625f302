#pragma once
/// @file Step 2 of H∞ synthesis: bring the plant to the normalised form of the formulas,
///
///   D12 = [0; I],  D21 = [0  I],  D22 = 0,
///
/// by orthogonal changes of z and w (which keep every closed-loop H∞ norm), non-singular changes
/// of u and y (undone on the controller), a diagonal power-of-two state scaling
/// (lti::balance_states, cf. SLICOT TB01ID) and the loop shift that removes D22: the controller K0
/// designed for D22 = 0 gives K = K0 (I + D22 K0)⁻¹ for the true plant.
///
/// With the SVDs D12 = U12 [0; Σ12] V12ᵀ and D21 = U21 [0 Σ21] V21ᵀ (singular blocks placed last):
///   ũ = Σ12 V12ᵀ u,  z̃ = U12ᵀ z,  w = V21 w̃,  ỹ = Σ21⁻¹ U21ᵀ y.
/// Reference: Safonov, Limebeer & Chiang, Int. J. Control 50 (1989) 2467–2488, §3 (loop
/// shifting); Zhou, Doyle & Glover (1996) §17.2; the same steps as SLICOT SB10PD.
#include <optional>

#include "core/types.h"
#include "lti/state_space.h"
#include "synthesis/generalized_plant.h"

namespace maglev::synthesis {

struct NormalizedPlant {
  GeneralizedPlant plant;    ///< continuous, D12 = [0; I], D21 = [0 I], D22 = 0, balanced states
  Matrix D22;                ///< the removed feedthrough in normalised coordinates (ny×nu)
  Matrix u_from_normalized;  ///< u = u_from_normalized · ũ  (= V12 Σ12⁻¹)
  Matrix y_to_normalized;    ///< ỹ = y_to_normalized · y   (= Σ21⁻¹ U21ᵀ)
  Vector state_scaling;      ///< x = diag(t) x̃
};

/// Normalises P (continuous time; (A2) must hold, see check_hinf_assumptions). `balance` turns the
/// state scaling on (it is exact: powers of two).
NormalizedPlant normalize_plant(const GeneralizedPlant& P, bool balance = true);

/// The controller of the original plant from K̃0 designed for the normalised one: loop shift
/// K̃ = K̃0 (I + D̃22 K̃0)⁻¹, then u = u_from · K̃ · y_to · y. nullopt when the loop shift is not
/// well-posed (I + D̃22 D̃k singular to working precision).
std::optional<lti::StateSpace> recover_controller(const NormalizedPlant& N,
                                                  const lti::StateSpace& K0);

/// X of the original coordinates from X̃ of the scaled ones (x = T x̃: X = T⁻ᵀ X̃ T⁻¹).
Matrix unscale_x(const NormalizedPlant& N, const Matrix& Xs);
/// Y of the original coordinates (Y = T Ỹ Tᵀ).
Matrix unscale_y(const NormalizedPlant& N, const Matrix& Ys);

}  // namespace maglev::synthesis
