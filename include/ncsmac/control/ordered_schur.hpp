// An ordered complex Schur decomposition: T = U S Uᴴ with S upper triangular and the
// eigenvalues a predicate selects first on S's diagonal, so that the first k columns of U are
// an orthonormal basis of the invariant subspace of those k eigenvalues. The DARE's Schur
// method (control/riccati.hpp) takes the subspace of the stable eigenvalues from it.
//
// Eigen's ComplexSchur gives the unordered form; the reordering swaps adjacent diagonal
// entries with one Givens rotation each (Bai & Demmel 1993; LAPACK's ztrexc): in the complex
// form every block is 1×1, so no 2×2 block swaps (LAPACK's dlaexc) are needed, and every
// step is unitary, so the basis stays orthonormal to working precision.
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <functional>

#include "ncsmac/core/linalg.hpp"

namespace ncsmac {

struct OrderedSchur {
  Eigen::MatrixXcd S;  // upper triangular; the selected eigenvalues first
  Eigen::MatrixXcd U;  // unitary, T = U S Uᴴ
  Eigen::Index selected = 0;  // how many eigenvalues the predicate selected
};

// The ordered form of a square real T; `select(λ)` says whether λ goes first. Within each
// group the eigenvalues keep Eigen's order. std::runtime_error when the Schur iteration does
// not converge.
OrderedSchur ordered_complex_schur(const Matrix& T,
                                   const std::function<bool(std::complex<double>)>& select);

}  // namespace ncsmac
