#pragma once
// Helpers shared by the lti tests: seeded random systems and frequency-response comparisons.
#include <random>
#include <vector>

#include "core/types.h"
#include "lti/state_space.h"

namespace maglev::lti::test {

/// A random stable continuous system: A = −(shift)·I + random, shifted so that every pole has
/// real part ≤ −0.1 (fixed seed: reproducible).
StateSpace random_stable_system(int n, int m, int p, unsigned seed, double d_scale = 1.0);

/// max_k ‖G1(jω_k) − G2(jω_k)‖_max / max(max_k ‖G2(jω_k)‖_max, tiny) over the frequencies w.
double relative_response_difference(const StateSpace& G1, const StateSpace& G2, const Vector& w);

/// The same for a precomputed reference response.
double relative_response_difference(const std::vector<ComplexMatrix>& H1,
                                    const std::vector<ComplexMatrix>& H2);

}  // namespace maglev::lti::test
