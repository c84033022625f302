#pragma once
/// @file Outcome of a numerical algorithm, reported in its result struct (never thrown).
#include <string>
#include <string_view>

namespace maglev {

enum class Status {
  kSolved,                 ///< solved to the requested accuracy
  kSolvedInaccurately,     ///< a solution, but its residual/certificate is worse than asked
  kAssumptionViolated,     ///< an assumption of the algorithm fails; the message names which
  kInfeasible,             ///< no solution exists within the bounds (e.g. no γ ≤ gmax)
  kNoStabilizingSolution,  ///< e.g. a Riccati equation without a stabilising solution
  kNumericalFailure,       ///< the computation broke down (e.g. QR/Schur did not converge)
};

std::string_view to_string(Status s);

/// True when the status carries a usable answer.
inline bool has_solution(Status s) {
  return s == Status::kSolved || s == Status::kSolvedInaccurately;
}

}  // namespace maglev
