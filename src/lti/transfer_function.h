#pragma once
/// @file Transfer functions: a p×m matrix of rational functions G_ij = num_ij / den_ij, polynomial
/// coefficients highest power first (MATLAB/Octave `tf` order), continuous (Ts = 0, in s) or
/// discrete (Ts > 0, in z); with conversion to and from state space.
#include <vector>

#include "core/types.h"
#include "lti/state_space.h"

namespace maglev::lti {

/// Coefficients, highest power first: [c0, c1, …, cn] is c0 xⁿ + c1 xⁿ⁻¹ + … + cn.
using Polynomial = Vector;

/// p(x) by Horner's scheme.
Complex evaluate_polynomial(const Polynomial& p, Complex x);

/// The monic real polynomial with the given roots, ∏ (x − r_k). Complex roots should come in
/// conjugate pairs; the imaginary parts of the coefficients (rounding only) are dropped.
Polynomial polynomial_from_roots(const ComplexVector& roots);

/// Leading zeros removed (an all-zero polynomial becomes [0]).
Polynomial trim_polynomial(const Polynomial& p);

/// a·b (the convolution of the coefficients); [0] when either is empty.
Polynomial multiply_polynomials(const Polynomial& a, const Polynomial& b);
/// a + b, the coefficients aligned at the constant term.
Polynomial add_polynomials(const Polynomial& a, const Polynomial& b);

/// Strict Hurwitz test: every root in Re x < 0. Routh–Hurwitz criterion (Routh 1877; e.g.
/// Franklin, Powell & Emami-Naeini, "Feedback Control of Dynamic Systems", §3.6): with the
/// leading coefficient made positive, all roots are in the open left half-plane iff every entry
/// of the first column of the Routh array is positive. A zero entry (a root on the imaginary
/// axis or a symmetric pair) is "not strictly stable", which is exactly the boundary case.
/// The variable is scaled, x = ω₀σ with ω₀ = |c[n]/c[0]|^(1/n), so that the array of a
/// polynomial whose roots span many decades stays balanced. Non-finite coefficients: false.
bool is_hurwitz(const Polynomial& p);

/// Roots, by the eigenvalues of the companion matrix of the scaled polynomial (x = ω₀σ as in
/// is_hurwitz, so that roots spanning decades give a balanced matrix); roots at the origin
/// exactly. For reporting and tests, not for deciding stability (is_hurwitz does).
ComplexVector polynomial_roots(const Polynomial& p);

class TransferFunction {
 public:
  using Entries = std::vector<std::vector<Polynomial>>;  ///< [row i][column j]

  /// The empty (0×0) continuous transfer function.
  TransferFunction() = default;
  /// num[i][j] / den[i][j], p×m (all rows the same length). InvalidInput on ragged shapes, an
  /// empty or all-zero denominator, NaN/Inf coefficients, or Ts < 0.
  TransferFunction(Entries num, Entries den, double Ts = 0.0);
  /// A SISO transfer function num/den.
  static TransferFunction siso(Polynomial num, Polynomial den, double Ts = 0.0);
  /// A static gain K (every denominator 1).
  static TransferFunction gain(const Matrix& K, double Ts = 0.0);

  Eigen::Index ny() const { return static_cast<Eigen::Index>(num_.size()); }
  Eigen::Index nu() const { return num_.empty() ? nu_ : static_cast<Eigen::Index>(num_[0].size()); }
  double Ts() const { return Ts_; }
  bool is_discrete() const { return Ts_ > 0.0; }
  const Polynomial& num(Eigen::Index i, Eigen::Index j) const;
  const Polynomial& den(Eigen::Index i, Eigen::Index j) const;
  const Entries& num() const { return num_; }
  const Entries& den() const { return den_; }

  /// Every entry proper: deg num ≤ deg den (after removing leading zeros).
  bool is_proper() const;
  /// G(x) at one point x (s or z); entries whose denominator vanishes there are complex Inf.
  ComplexMatrix evaluate(Complex x) const;

 private:
  Entries num_, den_;
  Eigen::Index nu_ = 0;
  double Ts_ = 0.0;
};

/// Relative (∞-norm of the monic coefficients) difference below which to_state_space treats two
/// denominators as the same polynomial: far above the ~1e-15 rounding of computed coefficients,
/// far below any difference that means distinct dynamics.
inline constexpr double kCommonDenominatorTol = 1e-10;

/// A state-space realisation in controllable canonical form (companion A of the monic
/// denominator, B = e₁, C the numerator's remainder, D its quotient; Kailath 1980, §2.1). MIMO:
/// in each column, one such block per distinct denominator (entries of the column sharing it
/// read the same states), the blocks stacked block-diagonally, then reduced by
/// minimal_realization (analysis.h). A SISO result is the controllable canonical form itself, of
/// order deg den (minimal when num and den are coprime). InvalidInput if an entry is improper.
StateSpace to_state_space(const TransferFunction& tf);

/// The transfer function of a system, entry by entry: the entry's minimal realisation (A_e, b,
/// c, d) gives den = det(sI − A_e) from its eigenvalues, and the numerator from the determinant
/// identity c adj(sI − A_e) b = [det(sI − A_e + α b c) − det(sI − A_e)] / α (α scales b c to the
/// size of A_e; Emami-Naeini & Van Dooren 1982 discuss the alternatives). Each denominator is
/// monic; a numerator may have leading zeros trimmed (its degree is the entry's).
TransferFunction to_transfer_function(const StateSpace& sys, double tol = 0.0);

/// G(0) (continuous) or G(1) (discrete) of a transfer function, computed on each entry's
/// realisation with dc_gain(StateSpace) (analysis.h): +Inf where the entry has a pole there that
/// its numerator does not cancel. InvalidInput if an entry is improper.
Matrix dc_gain(const TransferFunction& tf);

}  // namespace maglev::lti
