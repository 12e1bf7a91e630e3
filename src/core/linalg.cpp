#include "ncsmac/core/linalg.hpp"

#include <Eigen/Eigenvalues>

namespace ncsmac {

double spectral_radius(const Matrix& square) {
  if (square.size() == 0) return 0.0;
  if (square.rows() == 1) return std::abs(square(0, 0));
  return Eigen::EigenSolver<Matrix>(square, false).eigenvalues().cwiseAbs().maxCoeff();
}

bool all_finite(const Matrix& m) { return m.allFinite(); }

double asymmetry(const Matrix& square) {
  if (square.size() == 0) return 0.0;
  return (square - square.transpose()).cwiseAbs().maxCoeff();
}

double min_symmetric_eigenvalue(const Matrix& square) {
  if (square.size() == 0) return 0.0;
  const Matrix symmetric = 0.5 * (square + square.transpose());
  return Eigen::SelfAdjointEigenSolver<Matrix>(symmetric, Eigen::EigenvaluesOnly)
      .eigenvalues()
      .minCoeff();
}

}  // namespace ncsmac
