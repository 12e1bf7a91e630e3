// Validation of model matrices, shared by LtiSystem and ErrorModel: each check throws a
// ModelError naming `field`. Symmetry and definiteness are judged to a relative tolerance of
// 1e-9 of the matrix's largest entry, so the paper's tiny pendulum covariance (entries ~1e-7)
// is checked as strictly as a unit one (a file's 17 significant digits keep a symmetric matrix
// symmetric to ~1e-16).
#pragma once

#include "ncsmac/core/linalg.hpp"

namespace ncsmac {

void require_shape(const char* field, const Matrix& m, Eigen::Index rows, Eigen::Index cols);
void require_finite(const char* field, const Matrix& m);
void require_symmetric(const char* field, const Matrix& m);
void require_positive_semidefinite(const char* field, const Matrix& m);
void require_positive_definite(const char* field, const Matrix& m);

}  // namespace ncsmac
