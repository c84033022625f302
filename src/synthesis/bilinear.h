#pragma once
/// @file The bilinear (Tustin, unit-α, no prewarp) map between discrete and continuous time used
/// to solve discrete H∞ problems with the continuous algorithm:
///
///   z = (1 + s)/(1 − s),  s = (z − 1)/(z + 1).
///
/// It maps the unit circle onto the imaginary axis and the open unit disc onto the open left
/// half-plane, so it preserves stability, the H∞ norm, linear fractional transformations and the
/// H∞ assumptions (with z = −1 ↔ s = ∞, so "D" of the continuous plant is P(z = −1)).
/// Realisations (derived from (zI − A)⁻¹ = (1 − s)(sI − Ac)⁻¹(I + A)⁻¹):
///   to continuous: Ac = (I + A)⁻¹(A − I), Bc = √2 (I + A)⁻¹ B, Cc = √2 C (I + A)⁻¹,
///                  Dc = D − C (I + A)⁻¹ B;
///   to discrete:   Ad = (I − Ac)⁻¹(I + Ac), Bd = √2 (I − Ac)⁻¹ Bc, Cd = √2 Cc (I − Ac)⁻¹,
///                  Dd = Dc + Cc (I − Ac)⁻¹ Bc.
/// Reference: Zhou, Doyle & Glover (1996) §21.1 (the same map for discrete H∞); Safonov,
/// Limebeer & Chiang, Int. J. Control 50 (1989) §5.
#include <optional>

#include "lti/state_space.h"

namespace maglev::synthesis {

/// Continuous equivalent of a discrete system, or nullopt when A has an eigenvalue at −1 (to
/// working precision: I + A numerically singular), where the map is undefined.
std::optional<lti::StateSpace> bilinear_to_continuous(const lti::StateSpace& discrete);

/// Discrete equivalent (sample time `Ts`, which only labels the result) of a continuous system,
/// or nullopt when Ac has an eigenvalue at +1.
std::optional<lti::StateSpace> bilinear_to_discrete(const lti::StateSpace& continuous, double Ts);

}  // namespace maglev::synthesis
