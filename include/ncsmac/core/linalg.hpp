// Linear-algebra vocabulary shared by every area: dense matrices and vectors of doubles
// (Eigen), and the few helpers the control layer needs on them.
#pragma once

#include <Eigen/Dense>

namespace ncsmac {

using Matrix = Eigen::MatrixXd;
using Vector = Eigen::VectorXd;

// Largest eigenvalue modulus of a square matrix; 0 for an empty one.
double spectral_radius(const Matrix& square);

// True when every entry is finite (no NaN, no infinity).
bool all_finite(const Matrix& m);

// max |m(i,j) − m(j,i)| over all entries of a square matrix.
double asymmetry(const Matrix& square);

// Same shape and the same entries (Eigen's == requires the same shape).
inline bool same_matrix(const Matrix& a, const Matrix& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() && a == b;
}

// Smallest eigenvalue of the symmetric part of a square matrix.
double min_symmetric_eigenvalue(const Matrix& square);

}  // namespace ncsmac
