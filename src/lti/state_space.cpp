#include "lti/state_space.h"

#include <cmath>

#include "core/checks.h"

namespace maglev::lti {

StateSpace::StateSpace(Matrix A, Matrix B, Matrix C, Matrix D, double Ts)
    : A_(std::move(A)), B_(std::move(B)), C_(std::move(C)), D_(std::move(D)), Ts_(Ts) {
  constexpr std::string_view where = "StateSpace";
  demand_square(A_, where, "A");
  const auto n = A_.rows();
  // An empty B or C with no states is fine whatever its stored shape: normalise it.
  if (n == 0) {
    B_.resize(0, D_.cols());
    C_.resize(D_.rows(), 0);
  }
  demand(B_.rows() == n, where,
         "B has " + std::to_string(B_.rows()) + " rows, A has " + std::to_string(n));
  demand(C_.cols() == n, where,
         "C has " + std::to_string(C_.cols()) + " columns, A has " + std::to_string(n));
  demand_shape(D_, C_.rows(), B_.cols(), where, "D");
  demand_finite(A_, where, "A");
  demand_finite(B_, where, "B");
  demand_finite(C_, where, "C");
  demand_finite(D_, where, "D");
  demand(std::isfinite(Ts_) && Ts_ >= 0.0, where, "Ts must be a finite number >= 0");
}

StateSpace StateSpace::gain(Matrix D, double Ts) {
  const auto p = D.rows(), m = D.cols();
  return StateSpace(Matrix(0, 0), Matrix(0, m), Matrix(p, 0), std::move(D), Ts);
}

}  // namespace maglev::lti
