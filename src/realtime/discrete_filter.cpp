#include "realtime/discrete_filter.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <utility>

#include "core/checks.h"
#include "core/number_text.h"
#include "lti/analysis.h"
#include "mateq/lyapunov.h"

namespace maglev::rt {

namespace {

constexpr const char* kWhere = "DiscreteFilter::configure";

/// Below this reciprocal condition number of (I − A) the steady state (I − A)⁻¹B is treated as
/// nonexistent: a pole within ~1e-12 of z = 1 makes the DC gain meaningless in double precision.
constexpr double kSteadyStateMinRcond = 1e-12;

std::vector<double> row_major(const Matrix& m) {
  std::vector<double> v(static_cast<std::size_t>(m.size()));
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j)
      v[static_cast<std::size_t>(i * m.cols() + j)] = m(i, j);
  return v;
}

Matrix from_row_major(const std::vector<double>& v, std::size_t rows, std::size_t cols) {
  Matrix m(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
  for (std::size_t i = 0; i < rows; ++i)
    for (std::size_t j = 0; j < cols; ++j)
      m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = v[i * cols + j];
  return m;
}

// The realisation scaled by lti's state balancing (a diagonal similarity).
void scale_states(Matrix& a, Matrix& b, Matrix& c) {
  const Vector t = lti::balancing_scaling(a, b, c);
  a = t.cwiseInverse().asDiagonal() * a * t.asDiagonal();
  b = t.cwiseInverse().asDiagonal() * b;
  c = c * t.asDiagonal();
}

// The balanced realisation of `sys` (n ≥ 1), both Gramians equal to the Hankel singular values;
// a, b, c on entry are sys's own matrices.
void balance_realisation(const lti::StateSpace& sys, Matrix& a, Matrix& b, Matrix& c) {
  const Eigen::Index n = sys.nx();
  // Gramians: P = A P Aᵀ + B Bᵀ (controllability), Q = Aᵀ Q A + Cᵀ C (observability), by
  // mateq's Stein solver (Bartels–Stewart); they are the Gramians only for a stable A.
  demand(lti::is_stable(sys), kWhere, "kBalanced needs a stable system (|eigenvalues of A| < 1)");
  // The state balancing first (exact, powers of 2): the Schur-form solver's error grows
  // with the conditioning of A's eigenvectors, which a badly scaled realisation inflates.
  {
    lti::BalancedStates scaled = lti::balance_states(a, b, c);
    a = std::move(scaled.A);
    b = std::move(scaled.B);
    c = std::move(scaled.C);
  }
  const mateq::LyapunovResult gp = mateq::solve_discrete_lyapunov(a, b * b.transpose());
  const mateq::LyapunovResult gq = mateq::solve_discrete_lyapunov(a.transpose(), c.transpose() * c);
  demand(gp.status == Status::kSolved && gq.status == Status::kSolved, kWhere,
         "kBalanced: the Gramians were not computed (" + gp.message + gq.message + ")");
  const Matrix p = 0.5 * (gp.X + gp.X.transpose());
  const Matrix q = 0.5 * (gq.X + gq.X.transpose());
  // Square-root balancing (Laub, Heath, Paige, Ward 1987): P = R Rᵀ, Q = L Lᵀ,
  // Lᵀ R = U Σ Vᵀ, T = R V Σ^{-1/2}, T⁻¹ = Σ^{-1/2} Uᵀ Lᵀ; then both Gramians equal Σ.
  Eigen::LLT<Matrix> pc(p), qc(q);
  demand(pc.info() == Eigen::Success && qc.info() == Eigen::Success, kWhere,
         "kBalanced needs a minimal system (a Gramian is singular)");
  const Matrix r = pc.matrixL();
  const Matrix l = qc.matrixL();
  Eigen::JacobiSVD<Matrix> svd(l.transpose() * r, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Vector& hsv = svd.singularValues();  // Hankel singular values
  // A Hankel singular value below n·ε·σ₁ means a (numerically) uncontrollable or
  // unobservable mode: balancing would divide by it.
  demand(hsv(n - 1) > static_cast<double>(n) * std::numeric_limits<double>::epsilon() * hsv(0),
         kWhere,
         "kBalanced needs a minimal system (Hankel singular value ratio " +
             fixed_text(hsv(n - 1) / hsv(0), 6) + ")");
  const Vector s_inv_sqrt = hsv.cwiseSqrt().cwiseInverse();
  const Matrix t = r * svd.matrixV() * s_inv_sqrt.asDiagonal();
  const Matrix t_inv = s_inv_sqrt.asDiagonal() * svd.matrixU().transpose() * l.transpose();
  a = t_inv * a * t;
  b = t_inv * b;
  c = c * t;
}

// (I − A)⁻¹B; nullopt when I − A is singular to working accuracy (kSteadyStateMinRcond) or
// the solve overflows.
std::optional<Matrix> steady_state_gain(const Matrix& a, const Matrix& b) {
  const Eigen::Index n = a.rows();
  if (n == 0) return Matrix(0, b.cols());
  Eigen::PartialPivLU<Matrix> lu(Matrix::Identity(n, n) - a);
  if (!(lu.rcond() > kSteadyStateMinRcond)) return std::nullopt;
  Matrix s = lu.solve(b);
  if (!s.allFinite()) return std::nullopt;
  return s;
}

}  // namespace

void DiscreteFilter::configure(const lti::StateSpace& sys, const DiscreteFilterOptions& options) {
  demand(sys.is_discrete(), kWhere, "the system is continuous (Ts = 0); discretize it first");
  demand(sys.nu() >= 1 && sys.ny() >= 1, kWhere, "the system needs at least one input and output");
  Matrix a = sys.A(), b = sys.B(), c = sys.C();
  const Matrix& d = sys.D();
  const Eigen::Index n = sys.nx();

  switch (options.realisation) {
    case Realisation::kAsGiven:
      break;
    case Realisation::kScaled:
      if (n > 0) scale_states(a, b, c);
      break;
    case Realisation::kBalanced:
      if (n > 0) balance_realisation(sys, a, b, c);
      break;
    default:
      throw InvalidInput(std::string(kWhere) + ": unknown realisation");
  }
  demand_finite(a, kWhere, "A (after the change of coordinates)");
  demand_finite(b, kWhere, "B (after the change of coordinates)");
  demand_finite(c, kWhere, "C (after the change of coordinates)");

  n_ = static_cast<std::size_t>(n);
  m_ = static_cast<std::size_t>(sys.nu());
  p_ = static_cast<std::size_t>(sys.ny());
  ts_ = sys.Ts();
  delay_ = options.one_sample_delay;
  a_ = row_major(a);
  b_ = row_major(b);
  c_ = row_major(c);
  d_ = row_major(d);

  // (I − A)⁻¹B, the state's steady state per unit input; none when I − A is singular to working
  // accuracy (an empty state has one trivially).
  const std::optional<Matrix> s = steady_state_gain(a, b);
  has_steady_state_ = s.has_value();
  ss_ = s ? row_major(*s) : std::vector<double>(n_ * m_, 0.0);
  xs_.assign(2 * n_, 0.0);
  cur_ = 0;
  y_delayed_.assign(p_, 0.0);
  y_scratch_.assign(p_, 0.0);
}

void DiscreteFilter::step(std::span<const double> u, std::span<double> y) noexcept {
  const double* x = x_cur();
  double* yo = delay_ ? y_scratch_.data() : y.data();
  for (std::size_t i = 0; i < p_; ++i) {
    double s = 0.0;
    const double* ci = c_.data() + i * n_;
    const double* di = d_.data() + i * m_;
    for (std::size_t j = 0; j < n_; ++j) s += ci[j] * x[j];
    for (std::size_t j = 0; j < m_; ++j) s += di[j] * u[j];
    yo[i] = s;
  }
  double* xn = x_next();
  for (std::size_t i = 0; i < n_; ++i) {
    double s = 0.0;
    const double* ai = a_.data() + i * n_;
    const double* bi = b_.data() + i * m_;
    for (std::size_t j = 0; j < n_; ++j) s += ai[j] * x[j];
    for (std::size_t j = 0; j < m_; ++j) s += bi[j] * u[j];
    xn[i] = s;
  }
  cur_ = n_ - cur_;
  if (delay_) {
    for (std::size_t i = 0; i < p_; ++i) y[i] = y_delayed_[i];
    std::swap(y_delayed_, y_scratch_);
  }
}

void DiscreteFilter::reset() noexcept {
  std::fill(xs_.begin(), xs_.end(), 0.0);
  cur_ = 0;
  std::fill(y_delayed_.begin(), y_delayed_.end(), 0.0);
}

bool DiscreteFilter::initialise_steady_state(std::span<const double> u) noexcept {
  if (!has_steady_state_) return false;
  for (std::size_t i = 0; i < n_; ++i) {
    double s = 0.0;
    for (std::size_t j = 0; j < m_; ++j) s += ss_[i * m_ + j] * u[j];
    x_cur()[i] = s;
  }
  // the delayed output, too, starts at the steady-state output y = C x + D u
  for (std::size_t i = 0; i < p_; ++i) {
    double s = 0.0;
    for (std::size_t j = 0; j < n_; ++j) s += c_[i * n_ + j] * x_cur()[j];
    for (std::size_t j = 0; j < m_; ++j) s += d_[i * m_ + j] * u[j];
    y_delayed_[i] = s;
  }
  return true;
}

bool DiscreteFilter::initialise_steady_state(double u) noexcept {
  return initialise_steady_state(std::span<const double>(&u, 1));
}

double DiscreteFilter::steady_state_output(double u) const noexcept {
  if (!has_steady_state_) return std::numeric_limits<double>::quiet_NaN();
  double y = d_[0] * u;
  for (std::size_t j = 0; j < n_; ++j) y += c_[j] * ss_[j * m_] * u;
  return y;
}

lti::StateSpace DiscreteFilter::realisation() const {
  return lti::StateSpace(from_row_major(a_, n_, n_), from_row_major(b_, n_, m_),
                         from_row_major(c_, p_, n_), from_row_major(d_, p_, m_), ts_);
}

}  // namespace maglev::rt
