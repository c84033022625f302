#pragma once
/// @file The generalised plant of H∞ synthesis with its w/u/z/y partition (PAPER.md eq. 10):
///
///        ⎡ A  │ B1   B2  ⎤     inputs  [w; u]: w exogenous (nw), u control (ncon = nu)
///    P = ⎢ C1 │ D11  D12 ⎥     outputs [z; y]: z performance (nz), y measured (nmeas = ny)
///        ⎣ C2 │ D21  D22 ⎦
///
/// The last ncon inputs are u and the last nmeas outputs are y (INTERFACES.md, `hinfsyn`).
/// Reference: Zhou, Doyle & Glover, "Robust and Optimal Control" (1996), §14.1, eq. (14.1).
#include "core/types.h"
#include "lti/state_space.h"

namespace maglev::synthesis {

class GeneralizedPlant {
 public:
  /// Partitions `sys`. InvalidInput unless 1 ≤ ncon < inputs and 1 ≤ nmeas < outputs (w and z
  /// must not be empty: an H∞ problem without exogenous input or performance output is not one).
  GeneralizedPlant(lti::StateSpace sys, Eigen::Index nmeas, Eigen::Index ncon);

  /// Builds P from its blocks (shapes checked; InvalidInput naming the block otherwise).
  static GeneralizedPlant from_blocks(const Matrix& A, const Matrix& B1, const Matrix& B2,
                                      const Matrix& C1, const Matrix& C2, const Matrix& D11,
                                      const Matrix& D12, const Matrix& D21, const Matrix& D22,
                                      double Ts = 0.0);

  const lti::StateSpace& system() const { return sys_; }
  double Ts() const { return sys_.Ts(); }
  bool is_discrete() const { return sys_.is_discrete(); }

  Eigen::Index nx() const { return sys_.nx(); }  ///< states n
  Eigen::Index nw() const { return sys_.nu() - nu_; }
  Eigen::Index nu() const { return nu_; }  ///< control inputs (ncon)
  Eigen::Index nz() const { return sys_.ny() - ny_; }
  Eigen::Index ny() const { return ny_; }  ///< measurements (nmeas)

  const Matrix& A() const { return sys_.A(); }
  auto B1() const { return sys_.B().leftCols(nw()); }
  auto B2() const { return sys_.B().rightCols(nu_); }
  auto C1() const { return sys_.C().topRows(nz()); }
  auto C2() const { return sys_.C().bottomRows(ny_); }
  auto D11() const { return sys_.D().topLeftCorner(nz(), nw()); }
  auto D12() const { return sys_.D().topRightCorner(nz(), nu_); }
  auto D21() const { return sys_.D().bottomLeftCorner(ny_, nw()); }
  auto D22() const { return sys_.D().bottomRightCorner(ny_, nu_); }

 private:
  lti::StateSpace sys_;
  Eigen::Index ny_ = 0, nu_ = 0;
};

}  // namespace maglev::synthesis
