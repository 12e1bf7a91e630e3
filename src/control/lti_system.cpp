#include "ncsmac/control/lti_system.hpp"

#include <fmt/format.h>

#include "ncsmac/core/config_error.hpp"

namespace ncsmac {
namespace {

// Relative tolerance for symmetry and definiteness: a matrix read from a file with 17
// significant digits is symmetric to about 1e-16 of its largest entry.
constexpr double kRelativeTolerance = 1e-9;

void require_shape(const char* field, const Matrix& m, Eigen::Index rows, Eigen::Index cols) {
  if (m.rows() != rows || m.cols() != cols) {
    throw ModelError(field, fmt::format("must be {}x{}, is {}x{}", rows, cols, m.rows(), m.cols()));
  }
}

void require_finite(const char* field, const Matrix& m) {
  if (!all_finite(m)) throw ModelError(field, "has a NaN or infinite entry");
}

// The largest entry: tolerances are relative to the matrix itself, so the paper's tiny
// pendulum covariance (entries ~1e-7) is checked as strictly as a unit one.
double scale_of(const Matrix& m) { return m.cwiseAbs().maxCoeff(); }

void require_symmetric(const char* field, const Matrix& m) {
  const double tolerance = kRelativeTolerance * scale_of(m);
  if (asymmetry(m) > tolerance) {
    throw ModelError(field, fmt::format("must be symmetric; max |M(i,j) - M(j,i)| = {:g}",
                                        asymmetry(m)));
  }
}

void require_semidefinite(const char* field, const Matrix& m) {
  require_symmetric(field, m);
  const double smallest = min_symmetric_eigenvalue(m);
  if (smallest < -kRelativeTolerance * scale_of(m)) {
    throw ModelError(field, fmt::format("must be positive semi-definite; smallest eigenvalue {:g}",
                                        smallest));
  }
}

void require_definite(const char* field, const Matrix& m) {
  require_symmetric(field, m);
  const double smallest = min_symmetric_eigenvalue(m);
  if (smallest <= kRelativeTolerance * scale_of(m)) {
    throw ModelError(field,
                     fmt::format("must be positive definite; smallest eigenvalue {:g}", smallest));
  }
}

}  // namespace

LtiSystem::LtiSystem(Matrix A, Matrix B, Matrix sigma, Matrix Q, Matrix R)
    : A_(std::move(A)), B_(std::move(B)), sigma_(std::move(sigma)), Q_(std::move(Q)),
      R_(std::move(R)) {
  const Eigen::Index n = A_.rows();
  if (n == 0) throw ModelError("A", "must not be empty");
  require_shape("A", A_, n, n);
  if (B_.rows() != n || B_.cols() == 0) {
    throw ModelError("B", fmt::format("must be {}xm with m >= 1, is {}x{}", n, B_.rows(),
                                      B_.cols()));
  }
  const Eigen::Index m = B_.cols();
  require_shape("sigma", sigma_, n, n);
  require_shape("Q", Q_, n, n);
  require_shape("R", R_, m, m);
  require_finite("A", A_);
  require_finite("B", B_);
  require_finite("sigma", sigma_);
  require_finite("Q", Q_);
  require_finite("R", R_);
  require_semidefinite("sigma", sigma_);
  require_semidefinite("Q", Q_);
  require_definite("R", R_);
  // Store exactly symmetric weights and covariance, so that later results are too.
  sigma_ = 0.5 * (sigma_ + sigma_.transpose()).eval();
  Q_ = 0.5 * (Q_ + Q_.transpose()).eval();
  R_ = 0.5 * (R_ + R_.transpose()).eval();
}

}  // namespace ncsmac
