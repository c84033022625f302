#pragma once
/// @file Interconnections of state-space systems. Every function requires the systems to share
/// their time domain (equal Ts) and throws InvalidInput naming the function otherwise, or on
/// mismatched input/output counts. States are concatenated in argument order (G1's first).
/// Reference for the formulas: Zhou, Doyle & Glover 1996, "Robust and Optimal Control", §3.6 and
/// §10.1 (linear fractional transformations).
#include <vector>

#include "lti/state_space.h"

namespace maglev::lti {

/// y = G2 (G1 u): G1's outputs drive G2's inputs (MATLAB `series(G1, G2)` = G2·G1).
///   A = [A1 0; B2 C1 A2], B = [B1; B2 D1], C = [D2 C1 C2], D = D2 D1.
StateSpace series(const StateSpace& G1, const StateSpace& G2);

/// y = G1 u + G2 u (same inputs, same outputs).
StateSpace parallel(const StateSpace& G1, const StateSpace& G2);

enum class FeedbackSign { kNegative = -1, kPositive = +1 };

/// The closed loop y = G e, e = u + σ H y with σ = −1 (negative feedback, the default) or +1:
///   y = (I − σ G H)⁻¹ G u.
/// Well-posedness: I − σ D_G D_H must be invertible (InvalidInput "not well-posed" otherwise).
StateSpace feedback(const StateSpace& G, const StateSpace& H,
                    FeedbackSign sign = FeedbackSign::kNegative);

/// Unity feedback of G (H = I, square G).
StateSpace feedback(const StateSpace& G, FeedbackSign sign = FeedbackSign::kNegative);

/// Block-diagonal: inputs [u1; u2], outputs [y1; y2], y1 = G1 u1, y2 = G2 u2.
StateSpace append(const StateSpace& G1, const StateSpace& G2);

/// Vertical concatenation [G1; G2]: same inputs, outputs stacked [y1; y2].
StateSpace stack_outputs(const StateSpace& G1, const StateSpace& G2);

/// Horizontal concatenation [G1 G2]: inputs stacked [u1; u2], y = G1 u1 + G2 u2.
StateSpace stack_inputs(const StateSpace& G1, const StateSpace& G2);

/// The system with inputs and outputs selected/reordered: y_sel = G(rows, cols). Indices must be
/// in range (InvalidInput otherwise); repetition is allowed.
StateSpace select(const StateSpace& G, const std::vector<Eigen::Index>& outputs,
                  const std::vector<Eigen::Index>& inputs);

/// The lower linear fractional transformation (PAPER.md eqs. 12–13)
///   F_l(P, K) = P11 + P12 K (I − P22 K)⁻¹ P21,
/// P partitioned with inputs [w; u] (the last `ncon` are u) and outputs [z; y] (the last `nmeas`
/// are y); K maps y (nmeas inputs) to u (ncon outputs). With x = [x_P; x_K] and
/// Δ = I − D22 D_K (nmeas×nmeas), y = Δ⁻¹ (C2 x_P + D22 C_K x_K + D21 w) and u = C_K x_K + D_K y;
/// D22 ≠ 0 is handled exactly. Well-posedness (Zhou–Doyle–Glover 1996, Lemma 10.1): Δ must be
/// invertible; InvalidInput "lft: not well-posed: I - D22*DK is singular" otherwise.
StateSpace lft(const StateSpace& P, const StateSpace& K, Eigen::Index nmeas, Eigen::Index ncon);

}  // namespace maglev::lti
