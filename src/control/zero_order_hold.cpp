#include "ncsmac/control/zero_order_hold.hpp"

#include <cmath>
#include <fmt/format.h>
#include <unsupported/Eigen/MatrixFunctions>

#include "ncsmac/core/config_error.hpp"

namespace ncsmac {

DiscreteModel zero_order_hold(const Matrix& A_continuous, const Matrix& B_continuous,
                              double sample_period_s) {
  const Eigen::Index n = A_continuous.rows();
  if (n == 0 || A_continuous.cols() != n) {
    throw ModelError("A_continuous", fmt::format("must be square and non-empty, is {}x{}", n,
                                                 A_continuous.cols()));
  }
  if (B_continuous.rows() != n || B_continuous.cols() == 0) {
    throw ModelError("B_continuous", fmt::format("must be {}xm with m >= 1, is {}x{}", n,
                                                 B_continuous.rows(), B_continuous.cols()));
  }
  if (!all_finite(A_continuous)) throw ModelError("A_continuous", "has a NaN or infinite entry");
  if (!all_finite(B_continuous)) throw ModelError("B_continuous", "has a NaN or infinite entry");
  if (!(std::isfinite(sample_period_s) && sample_period_s > 0.0)) {
    throw ModelError("sample_period_s", fmt::format("must be a finite number > 0, is {}",
                                                    sample_period_s));
  }
  const Eigen::Index m = B_continuous.cols();
  Matrix augmented = Matrix::Zero(n + m, n + m);
  augmented.topLeftCorner(n, n) = A_continuous * sample_period_s;
  augmented.topRightCorner(n, m) = B_continuous * sample_period_s;
  const Matrix exponential = augmented.exp();
  return DiscreteModel{exponential.topLeftCorner(n, n), exponential.topRightCorner(n, m)};
}

}  // namespace ncsmac
