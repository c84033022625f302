#pragma once
/// @file Seeded random matrices for tests and benchmarks, filled column by column (so that a
/// given generator state always gives the same matrix).
#include <concepts>
#include <random>

#include "core/types.h"

namespace maglev::test_support {

/// Entries N(0, 1) drawn from `gen`.
template <std::uniform_random_bit_generator Generator>
Matrix random_normal_matrix(Eigen::Index rows, Eigen::Index cols, Generator& gen) {
  std::normal_distribution<double> d;
  Matrix M(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j)
    for (Eigen::Index i = 0; i < rows; ++i) M(i, j) = d(gen);
  return M;
}

/// Entries N(0, 1) from a std::mt19937 seeded with `seed`.
inline Matrix random_normal_matrix(Eigen::Index rows, Eigen::Index cols, unsigned seed) {
  std::mt19937 gen(seed);
  return random_normal_matrix(rows, cols, gen);
}

/// Entries uniform in [−1, 1) drawn from `gen`.
template <std::uniform_random_bit_generator Generator>
Matrix random_uniform_matrix(Eigen::Index rows, Eigen::Index cols, Generator& gen) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Matrix M(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j)
    for (Eigen::Index i = 0; i < rows; ++i) M(i, j) = u(gen);
  return M;
}

}  // namespace maglev::test_support
