#pragma once
/// @file A linear time-invariant system in state-space form, continuous or discrete.
///   continuous (Ts = 0):  ẋ = A x + B u,          y = C x + D u
///   discrete   (Ts > 0):  x[k+1] = A x[k] + B u[k], y[k] = C x[k] + D u[k],  t = k·Ts
#include "core/types.h"

namespace maglev::lti {

class StateSpace {
 public:
  /// A 0-state, 0-input, 0-output continuous system.
  StateSpace() = default;
  /// Validates the shapes (A n×n, B n×m, C p×n, D p×m), finiteness, and Ts ≥ 0 (finite);
  /// throws InvalidInput naming the matrix otherwise.
  StateSpace(Matrix A, Matrix B, Matrix C, Matrix D, double Ts = 0.0);

  /// A static gain y = D u (no states).
  static StateSpace gain(Matrix D, double Ts = 0.0);

  const Matrix& A() const { return A_; }
  const Matrix& B() const { return B_; }
  const Matrix& C() const { return C_; }
  const Matrix& D() const { return D_; }
  double Ts() const { return Ts_; }

  Eigen::Index nx() const { return A_.rows(); }  ///< number of states n
  Eigen::Index nu() const { return D_.cols(); }  ///< number of inputs m
  Eigen::Index ny() const { return D_.rows(); }  ///< number of outputs p
  bool is_discrete() const { return Ts_ > 0.0; }

 private:
  Matrix A_, B_, C_, D_;
  double Ts_ = 0.0;
};

}  // namespace maglev::lti
