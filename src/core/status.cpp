#include "core/status.h"

namespace maglev {

std::string_view to_string(Status s) {
  switch (s) {
    case Status::kSolved: return "solved";
    case Status::kSolvedInaccurately: return "solved inaccurately";
    case Status::kAssumptionViolated: return "assumption violated";
    case Status::kInfeasible: return "infeasible";
    case Status::kNoStabilizingSolution: return "no stabilising solution";
    case Status::kNumericalFailure: return "numerical failure";
  }
  return "unknown";
}

}  // namespace maglev
