#pragma once
/// @file Mixed-sensitivity weighting: the augmented (generalised) plant of MATLAB's
/// `augw(G, W1, W2, W3)` and first-order weights as MATLAB's `makeweight` builds them.
#include <optional>

#include "core/types.h"
#include "lti/state_space.h"
#include "synthesis/generalized_plant.h"

namespace maglev::synthesis {

/// The augmented plant and its partition: inputs [w; u], outputs [z1; z2; z3; y]. The last
/// `ncon` inputs are u and the last `nmeas` outputs are y (INTERFACES.md `hinfsyn`), so
/// `GeneralizedPlant(plant.P, plant.nmeas, plant.ncon)` (synthesis/generalized_plant.h) or
/// `maglev hinfsyn P.json --nmeas nmeas --ncon ncon` take it as it is.
struct AugmentedPlant {
  lti::StateSpace P;
  Eigen::Index nmeas = 0;  ///< = outputs of G (y = e)
  Eigen::Index ncon = 0;   ///< = inputs of G (u)
  Eigen::Index nz1 = 0;    ///< outputs of W1 (0 when W1 is omitted)
  Eigen::Index nz2 = 0;    ///< outputs of W2
  Eigen::Index nz3 = 0;    ///< outputs of W3
};

/// The generalised plant of mixed-sensitivity design, with MATLAB's `augw` sign convention
/// (Robust Control Toolbox, `augw` reference page; the same in python-control's `augw`):
///
///          ⎡ W1  −W1·G ⎤      z1 = W1 (w − G u)   →  F_l(P, K) = ⎡ W1·S   ⎤
///      P = ⎢ 0    W2   ⎥      z2 = W2 u                          ⎢ W2·K·S ⎥
///          ⎢ 0   W3·G  ⎥      z3 = W3 G u                        ⎣ W3·T   ⎦
///          ⎣ I    −G   ⎦      y  = w − G u  (= e = r − y_G, w the reference r)
///
/// with S = (I + G K)⁻¹ and T = G K (I + G K)⁻¹ for the controller u = K y (negative feedback
/// of the plant output is built into y = e). The S/KS/T design itself: Skogestad &
/// Postlethwaite, "Multivariable Feedback Control", 2nd ed. (2005), Ch. 2, Example 2.11.
///
/// Realisation: states [x_G; x_W1; x_W2; x_W3], e = w − C_G x_G − D_G u drives W1 and y_G =
/// C_G x_G + D_G u drives W3, so W3·G needs no improper W3 (weights are proper state-space
/// systems here).
///
/// G is p×m. Each weight may be omitted (std::nullopt: its z block is absent), SISO (applied to
/// every channel: W·I, as python-control does), or MIMO with p inputs (W1, W3) or m inputs (W2).
/// All systems must share Ts. InvalidInput (naming the weight) otherwise, or when every weight is
/// omitted (no performance output).
AugmentedPlant augw(const lti::StateSpace& G, const std::optional<lti::StateSpace>& W1,
                    const std::optional<lti::StateSpace>& W2,
                    const std::optional<lti::StateSpace>& W3);

/// The augmented plant as the partitioned plant of H∞ synthesis (w = r, u; z = [z1; z2; z3],
/// y = e): GeneralizedPlant(plant.P, plant.nmeas, plant.ncon).
GeneralizedPlant to_generalized_plant(const AugmentedPlant& plant);

/// The first-order weight of MATLAB's `makeweight(dcgain, [freq, mag], hfgain)`
/// (Robust Control Toolbox reference page): W(0) = dcgain, W(∞) = hfgain, |W(j·freq)| = mag
/// (mag = 1 by default: `makeweight(dcgain, wc, hfgain)` crosses 0 dB at wc):
///
///     W(s) = (hfgain·s + dcgain·a) / (s + a),   a = freq·√((mag² − hfgain²)/(dcgain² − mag²)),
///
/// realised as A = −a, B = √(a|dcgain − hfgain|), C = sign(dcgain − hfgain)·B, D = hfgain.
/// Assumes dcgain < mag < hfgain (a high-pass, e.g. W_T, W_KS) or dcgain > mag > hfgain (a
/// low-pass, e.g. W_S); all positive and finite, freq > 0. InvalidInput otherwise.
/// Continuous time only.
lti::StateSpace makeweight(double dcgain, double freq, double hfgain, double mag = 1.0);

}  // namespace maglev::synthesis
