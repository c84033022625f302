#include "core/checks.h"

namespace maglev {

std::string shape_string(Eigen::Index rows, Eigen::Index cols) {
  return std::to_string(rows) + "x" + std::to_string(cols);
}

void demand_finite(const Eigen::Ref<const Matrix>& m, std::string_view where,
                   std::string_view name) {
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < m.rows(); ++i)
      if (!std::isfinite(m(i, j)))
        throw InvalidInput(std::string(where) + ": " + std::string(name) + "[" +
                           std::to_string(i) + "][" + std::to_string(j) +
                           "] is not a finite number");
}

void demand_shape(const Eigen::Ref<const Matrix>& m, Eigen::Index rows, Eigen::Index cols,
                  std::string_view where, std::string_view name) {
  if (m.rows() != rows || m.cols() != cols)
    throw InvalidInput(std::string(where) + ": " + std::string(name) + " is " +
                       shape_string(m.rows(), m.cols()) + ", expected " +
                       shape_string(rows, cols));
}

void demand_square(const Eigen::Ref<const Matrix>& m, std::string_view where,
                   std::string_view name) {
  if (m.rows() != m.cols())
    throw InvalidInput(std::string(where) + ": " + std::string(name) + " is " +
                       shape_string(m.rows(), m.cols()) + ", expected square");
}

}  // namespace maglev
