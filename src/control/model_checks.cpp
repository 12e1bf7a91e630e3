#include "ncsmac/control/model_checks.hpp"

#include <fmt/format.h>

#include "ncsmac/core/config_error.hpp"

namespace ncsmac {
namespace {

constexpr double kRelativeTolerance = 1e-9;  // see model_checks.hpp

double scale_of(const Matrix& m) { return m.cwiseAbs().maxCoeff(); }

}  // namespace

void require_shape(const char* field, const Matrix& m, Eigen::Index rows, Eigen::Index cols) {
  if (m.rows() != rows || m.cols() != cols) {
    throw ModelError(field, fmt::format("must be {}x{}, is {}x{}", rows, cols, m.rows(), m.cols()));
  }
}

void require_finite(const char* field, const Matrix& m) {
  if (!all_finite(m)) throw ModelError(field, "has a NaN or infinite entry");
}

void require_symmetric(const char* field, const Matrix& m) {
  const double tolerance = kRelativeTolerance * scale_of(m);
  if (asymmetry(m) > tolerance) {
    throw ModelError(field, fmt::format("must be symmetric; max |M(i,j) - M(j,i)| = {:g}",
                                        asymmetry(m)));
  }
}

void require_positive_semidefinite(const char* field, const Matrix& m) {
  require_symmetric(field, m);
  const double smallest = min_symmetric_eigenvalue(m);
  if (smallest < -kRelativeTolerance * scale_of(m)) {
    throw ModelError(field, fmt::format("must be positive semi-definite; smallest eigenvalue {:g}",
                                        smallest));
  }
}

void require_positive_definite(const char* field, const Matrix& m) {
  require_symmetric(field, m);
  const double smallest = min_symmetric_eigenvalue(m);
  if (smallest <= kRelativeTolerance * scale_of(m)) {
    throw ModelError(field,
                     fmt::format("must be positive definite; smallest eigenvalue {:g}", smallest));
  }
}


}  // namespace ncsmac
