#include "mateq/lu_rcond.h"

#include <cmath>
#include <vector>

#include "mateq/lapack.h"

namespace maglev::mateq::detail {

double norm_1(const Eigen::Ref<const Matrix>& M) {
  return M.size() == 0 ? 0.0 : M.cwiseAbs().colwise().sum().maxCoeff();
}

double rcond_1(const Eigen::PartialPivLU<Matrix>& lu, double norm1_of_matrix) {
  const Matrix& f = lu.matrixLU();
  const int n = static_cast<int>(f.rows());
  if (n == 0) return 1.0;
  for (int i = 0; i < n; ++i)
    if (!(std::isfinite(f(i, i)) && f(i, i) != 0.0)) return 0.0;
  if (!(norm1_of_matrix > 0.0) || !std::isfinite(norm1_of_matrix)) return 0.0;
  std::vector<double> work(static_cast<std::size_t>(4 * n));
  std::vector<int> iwork(static_cast<std::size_t>(n));
  double rcond = 0.0;
  int info = 0;
  lapack::dgecon_("1", &n, f.data(), &n, &norm1_of_matrix, &rcond, work.data(), iwork.data(), &info,
                  1);
  return info == 0 && std::isfinite(rcond) ? rcond : 0.0;
}

}  // namespace maglev::mateq::detail
