#include "norms/detail/state_balancing.h"

#include <cmath>

namespace maglev::norms::detail {

BalancedStates balance_states(const Matrix& A, const Matrix& B, const Matrix& C) {
  BalancedStates r;
  balance_states(A, B, C, r);
  return r;
}

void balance_states(const Matrix& A, const Matrix& B, const Matrix& C, BalancedStates& r) {
  r.A = A;
  r.B = B;
  r.C = C;
  r.scaling.setOnes(A.rows());
  const auto n = A.rows();
  // A sweep that improves c + r by less than 5 % for every state ends the iteration (dgebal's
  // 0.95 factor); the sweep limit only guards against cycling.
  constexpr double kImprovement = 0.95;
  constexpr int kMaxSweeps = 100;
  for (int sweep = 0; sweep < kMaxSweeps; ++sweep) {
    bool changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double c = r.A.col(i).lpNorm<1>() - std::abs(r.A(i, i)) + r.C.col(i).lpNorm<1>();
      const double w = r.A.row(i).lpNorm<1>() - std::abs(r.A(i, i)) + r.B.row(i).lpNorm<1>();
      if (!(c > 0.0) || !(w > 0.0) || !std::isfinite(c) || !std::isfinite(w)) continue;
      // f = 2^k nearest to √(w/c) balances c·f against w/f.
      const int k = static_cast<int>(std::lround(0.5 * std::log2(w / c)));
      if (k == 0) continue;
      const double f = std::ldexp(1.0, k);
      if (c * f + w / f >= kImprovement * (c + w)) continue;
      r.A.col(i) *= f;
      r.C.col(i) *= f;
      r.A.row(i) /= f;
      r.B.row(i) /= f;
      r.scaling(i) *= f;
      changed = true;
    }
    if (!changed) break;
  }
}

}  // namespace maglev::norms::detail
