#pragma once
/// @file Eigenvalues of a real Hamiltonian matrix by Van Loan's square-reduced method (internal
/// to the norms layer).
#include <vector>

#include "core/types.h"

namespace maglev::norms::detail {

/// The eigenvalues ν of H1 for a Hamiltonian H = [F G; Q −Fᵀ] (G = Gᵀ, Q = Qᵀ), where
/// W = H² = [W11 W12; W21 W11ᵀ] (W12, W21 skew) is reduced by a symplectic orthogonal similarity
/// (the Paige–Van Loan form) to [H1 ⋆; 0 H1ᵀ] with H1 upper Hessenberg. The eigenvalues of H
/// are ±√ν. C. Van Loan, "A symplectic method for approximating all the eigenvalues of a
/// Hamiltonian matrix", Linear Algebra Appl. 61 (1984) 233–251; Benner, Kressner & Mehrmann,
/// "Skew-Hamiltonian and Hamiltonian eigenvalue problems", Proc. Conf. Appl. Math. Sci. Comput.
/// (2005), Alg. 5.
///
/// Why: half the order of a general eigenvalue computation on H (about 2× fewer flops than
/// dgeev on 2n), and an imaginary eigenvalue jω of H appears as a real negative ν = −ω², which a
/// real QR iteration keeps real — so eigenvalues on the axis are not pushed off it by rounding
/// unless two of them nearly coincide. The price: an eigenvalue μ of H is found with absolute
/// error O(ε‖H‖²/|μ|) instead of O(ε‖H‖), harmless here because the level-set method uses the
/// crossing frequencies only to pick test points.
///
/// Only the blocks W11, W12, W21 are stored and updated: diag(P, P) Householders and the
/// symplectic Givens rotations keep W22 = W11ᵀ and the skew symmetry of W12, W21, so W22 is never
/// formed and the skew blocks take a rank-2 update (P S P = S + v wᵀ − w vᵀ, w = τ S v), about
/// half the flops of updating the full 2n×2n matrix. Buffers are kept between calls of the same
/// order (the level-set iteration calls compute once per γ).
class SquaredHamiltonianEigenvalues {
 public:
  explicit SquaredHamiltonianEigenvalues(Eigen::Index n = 0);
  /// Sizes the buffers for order n (no allocation when n is unchanged).
  void resize(Eigen::Index n);
  /// False when the QR iteration failed.
  bool compute(const Matrix& F, const Matrix& G, const Matrix& Q);
  /// ν_i, i < n.
  Complex nu(Eigen::Index i) const {
    return Complex(wr_[static_cast<std::size_t>(i)], wi_[static_cast<std::size_t>(i)]);
  }
  /// ‖W‖₁ of the last W = H² (the scale of the rounding errors in ν).
  double w_norm() const { return w_norm_; }

 private:
  // One symplectic Givens rotation in the (k, n+k) plane of W = J W Jᵀ, on the stored blocks.
  void rotate(Eigen::Index k, double c, double s);
  // diag(P, P) W diag(P, P) for P = I − τ v vᵀ acting on indices j+1 … n−1 (v(0) = 1).
  void reflect(Eigen::Index j, const Vector& v, double tau);

  Eigen::Index n_ = -1;
  Matrix W11_, W12_, W21_, t1_;
  Vector work_, v_, w_, row_k_, row_nk_;
  std::vector<double> wr_, wi_, hwork_;
  double w_norm_ = 0.0;
};

}  // namespace maglev::norms::detail
