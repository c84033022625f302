#pragma once
/// @file The two kinds of failure that cross a library boundary (STYLE.md, "Results, not
/// surprises"). A numerical *outcome* (infeasible, not converged, assumption violated) is not an
/// exception: it is a Status in the algorithm's result (core/status.h).
#include <stdexcept>
#include <string>

namespace maglev {

/// The caller passed something invalid: wrong shapes, NaN/Inf, a value out of range, a file that
/// is not what it should be. The message names what and where. The command line maps it to exit 2.
class InvalidInput : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The input is valid but the problem it poses has no solution (no stabilising Riccati solution,
/// an H∞ assumption violated, no γ ≤ gmax). Thrown only by the command-line layer and other
/// boundaries that turn a Status into a failure; the command line maps it to exit 3.
class NoSolution : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace maglev
