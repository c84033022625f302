#pragma once
/// @file Basic linear-algebra types shared by every layer.
#include <Eigen/Dense>
#include <complex>

namespace maglev {

using Matrix = Eigen::MatrixXd;
using Vector = Eigen::VectorXd;
using ComplexMatrix = Eigen::MatrixXcd;
using ComplexVector = Eigen::VectorXcd;
using Complex = std::complex<double>;

}  // namespace maglev
