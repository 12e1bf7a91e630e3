#include "ncsmac/control/lti_system.hpp"

#include <fmt/format.h>

#include "ncsmac/control/model_checks.hpp"
#include "ncsmac/core/config_error.hpp"

namespace ncsmac {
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
  require_positive_semidefinite("sigma", sigma_);
  require_positive_semidefinite("Q", Q_);
  require_positive_definite("R", R_);
  // Store exactly symmetric weights and covariance, so that later results are too.
  sigma_ = 0.5 * (sigma_ + sigma_.transpose()).eval();
  Q_ = 0.5 * (Q_ + Q_.transpose()).eval();
  R_ = 0.5 * (R_ + R_.transpose()).eval();
}

}  // namespace ncsmac
