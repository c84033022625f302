#pragma once
/// @file Step 1 of H∞ synthesis: the standing assumptions of the two-Riccati solution, each
/// checked on its own so that a refusal names the one that fails.
///
///   (A1) (A, B2) stabilisable and (C2, A) detectable;
///   (A2) D12 has full column rank ncon and D21 full row rank nmeas;
///   (A3) ⎡A − jωI  B2 ⎤ has full column rank for every real ω  (P12 has no zero on the jω-axis);
///        ⎣  C1    D12 ⎦
///   (A4) ⎡A − jωI  B1 ⎤ has full row rank for every real ω     (P21 has no zero on the jω-axis).
///        ⎣  C2    D21 ⎦
/// Reference: Zhou, Doyle & Glover (1996) §14.1 (A1)–(A4) and §17.1; Glover & Doyle, Systems &
/// Control Letters 11 (1988) 167–172. These are continuous-time conditions: a discrete plant is
/// checked after the bilinear map (synthesis/bilinear.h), which maps the unit circle onto the axis.
#include <string>
#include <string_view>

#include "core/types.h"
#include "synthesis/generalized_plant.h"

namespace maglev::synthesis {

enum class HinfAssumption {
  kNone,              ///< all hold
  kD12Rank,           ///< (A2) rank D12 < ncon
  kD21Rank,           ///< (A2) rank D21 < nmeas
  kStabilizable,      ///< (A1) (A, B2) not stabilisable
  kDetectable,        ///< (A1) (C2, A) not detectable
  kP12ImaginaryZero,  ///< (A3) P12 has a zero on the imaginary axis
  kP21ImaginaryZero,  ///< (A4) P21 has a zero on the imaginary axis
};

std::string_view to_string(HinfAssumption a);

struct AssumptionReport {
  HinfAssumption failed = HinfAssumption::kNone;
  std::string message;  ///< names the assumption and the offending mode / frequency
  bool ok() const { return failed == HinfAssumption::kNone; }
};

/// Numerical rank of M: the number of singular values above max(rows, cols)·ε·σ̄(M) (the LAPACK
/// convention, xGELSS); 0 for a zero or empty matrix.
Eigen::Index numerical_rank(const Eigen::Ref<const Matrix>& M);

/// PBH test of stabilisability: no eigenvalue λ of A with Re λ ≥ −τ·‖A‖ for which
/// [A − λI, B] loses rank (σ_min ≤ rank_tol·‖[A B]‖). Hautus (1969); Zhou et al. Thm 3.2.
/// Returns the first offending eigenvalue in `mode` when not stabilisable.
bool is_stabilizable(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B,
                     Complex* mode = nullptr);

/// Zeros on the imaginary axis of the tall pencil [A − sI, B; C, D] with D of full column rank.
/// Compressing by D's range (D = U [Σ; 0] V') leaves the square part: a finite zero is an
/// eigenvalue of Â = A − B D⁺ C at which [Â − sI; U⊥'C] loses column rank (Emami-Naeini &
/// Van Dooren, Automatica 18 (1982)). Each eigenvalue of Â within √ε·‖Â‖ of the axis is projected
/// onto it, s = j·Im λ, and the rank is tested there; returns true with ω in `omega` if one fails.
bool has_imaginary_axis_zero(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B,
                             const Eigen::Ref<const Matrix>& C, const Eigen::Ref<const Matrix>& D,
                             double* omega = nullptr);

/// Checks (A2), (A1), (A3), (A4) in that order on a continuous-time plant and reports the first
/// that fails.
AssumptionReport check_hinf_assumptions(const GeneralizedPlant& P);

/// (A2) alone: rank D12 = ncon and rank D21 = nmeas (what the normalisation needs).
AssumptionReport check_rank_assumptions(const GeneralizedPlant& P);

}  // namespace maglev::synthesis
