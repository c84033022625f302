#pragma once
/// @file σ̄(G) on the imaginary axis or the unit circle from a Hessenberg form of A, computed
/// once, so that each frequency costs O(n²·m) (internal to the norms layer).
#include <vector>

#include "core/types.h"

namespace maglev::norms::detail {

/// Largest singular value of a complex matrix (0 for an empty one).
double sigma_max(const ComplexMatrix& G);

/// σ̄(D + C(zI − A)⁻¹B) by a dense complex LU of zI − A with two steps of iterative refinement
/// whose residuals are accumulated in long double (Higham, "Accuracy and Stability of Numerical
/// Algorithms", 2nd ed., §12.1). O(n³). +inf when zI − A is exactly singular.
double sigma_max_refined(const Matrix& A, const Matrix& B, const Matrix& C, const ComplexMatrix& D,
                         Complex z);

/// Evaluates σ̄(D + C(zI − A)⁻¹B) with z = jω (continuous) or z = e^{jθ} (discrete).
/// A = Q H Qᵀ (H upper Hessenberg, Q orthogonal) is computed once (Golub & Van Loan, §7.4.3;
/// Laub, IEEE TAC 26 (1981) 407–408, for frequency responses from a Hessenberg form), then
/// (zI − H) X = QᵀB is solved by Gaussian elimination with adjacent-row pivoting (O(n²) per
/// column) and G = D + (CQ) X.
class FrequencyEvaluator {
 public:
  FrequencyEvaluator() = default;
  FrequencyEvaluator(const Matrix& A, const Matrix& B, const Matrix& C, const Matrix& D,
                     bool discrete);
  /// Recomputes the Hessenberg form for a new system; the buffers of a previous system of the
  /// same shape are reused (no allocation of the O(n²) storage).
  void reset(const Matrix& A, const Matrix& B, const Matrix& C, const Matrix& D, bool discrete);

  /// The upper Hessenberg H (exact zeros below the subdiagonal).
  const Matrix& hessenberg() const { return H_; }

  /// Reduces H further to a real Schur form T = Zᵀ H Z by mateq::francis_qr, with QᵀB and CQ
  /// transformed alongside (Z is not formed), and returns the eigenvalues of A (the poles) in
  /// `poles`; from then on (until the next reset) sigma_max() solves (zI − T)X = ZᵀQᵀB by back
  /// substitution (real T: n²·m real-by-complex products, no elimination, against about four
  /// times that through H). The accurate sigma_max_refined() keeps the Hessenberg form. False
  /// (the Hessenberg evaluation kept, `poles` untouched) when the QR iteration did not converge.
  bool use_schur_form(ComplexVector& poles);

  /// σ̄(G(jω)) for continuous systems (ω = +inf: σ̄(D)); σ̄(G(e^{jθ})) for discrete ones (the
  /// argument is θ = ωTs). +inf when zI − H is exactly singular (z a pole).
  double sigma_max(double w);

  /// From now on (until the next reset) every sigma_max() is evaluated the slow, accurate way,
  /// as sigma_max_refined().
  void set_refined(bool refined) { refined_ = refined; }
  bool refined() const { return refined_; }
  /// σ̄ at the same argument to (nearly) full accuracy, in O(n²·m): X = (zI − A)⁻¹B from the
  /// Hessenberg factors, then steps of iterative refinement whose residuals B − (zI − A)X are
  /// accumulated in long double against the A given to reset() (mixed-precision refinement:
  /// Higham, "Accuracy and Stability of Numerical Algorithms", 2nd ed., §12.1; the reduction's
  /// rounding acts as a backward error of the solver, which refinement removes as it removes
  /// an LU's). Needed where that rounding (of the order of eps·‖A‖) moves poles that are small
  /// against ‖A‖ (a closed loop with poles from −2e-7 to −3e6 reads 1e-4 high at low frequency
  /// in plain double). Two steps, and more (up to eight) while the corrections contract fast
  /// enough to reach ~1e-12 within them; otherwise (a graded A, for which the reduction's
  /// backward error ε‖A‖ is too large) the dense LU refinement of detail::sigma_max_refined is
  /// used instead (O(n³)), and from then on (until the next reset) directly.
  double sigma_max_refined(double w);

 private:
  bool refined_ = false;
  bool hessenberg_refinement_failed_ = false;
  bool schur_ = false;
  // The Schur form and the transformed B, C of use_schur_form; the back substitution's real and
  // imaginary parts.
  Matrix T_, Bs_, Cs_, Dr_, Sr_, Si_, Gr_, Gi_;
  Vector wr_, wi_;
  /// (zI − T)⁻¹ Bs into Sr_ + jSi_; false when zI − T is exactly singular.
  bool schur_solve(Complex z);
  Matrix A_, B_, C_;  // as given to reset(), for sigma_max_refined()
  bool discrete_ = false;
  Eigen::HessenbergDecomposition<Matrix> hd_;
  Matrix H_, Bq_, Cq_, Q_;
  Vector house_work_;
  // The elimination's row swaps and multipliers (factor()); for sigma_max_refined: A, B, C in
  // long double and its buffers.
  using LongMatrix = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
  LongMatrix Al_, Bl_, Cl_, Xr_, Xi_, Rr_, Ri_;
  ComplexMatrix Xd_, Rd_;
  std::vector<char> swapped_;
  ComplexVector mult_;
  Vector qr_, qi_;
  ComplexMatrix Cqc_, Dc_, G_;
  // Row-major: the elimination and the back substitution run along rows.
  using RowMajor = Eigen::Matrix<Complex, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  RowMajor Bqc_, M_, X_, Y_;
  /// LU of zI − H into M_ (U), swapped_ and mult_, by Gaussian elimination with partial pivoting
  /// between adjacent rows (only row k+1 has an entry below the diagonal in column k). False
  /// when a pivot is exactly zero (z a pole).
  bool factor(Complex z);
  /// T ← (zI − H)⁻¹ T with the factors of the last factor().
  void solve_factored(RowMajor& T) const;
};

}  // namespace maglev::norms::detail
