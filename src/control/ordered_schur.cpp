#include "ncsmac/control/ordered_schur.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace ncsmac {
namespace {

using Complex = std::complex<double>;

// Swaps S(k, k) and S(k+1, k+1) of the upper triangular S and updates U so that U S Uᴴ is
// unchanged. With a = S(k,k), b = S(k,k+1), c = S(k+1,k+1), the vector x = [b, c − a]ᵀ is the
// eigenvector of the 2×2 block for c; the unitary G whose first column is x/‖x‖ turns the
// block into [[c, ·], [0, a]]. The new subdiagonal entry is zero in exact arithmetic and of
// the order ε‖S‖ in floating point; it is set to zero (as ztrexc does).
void swap_adjacent(Eigen::MatrixXcd& S, Eigen::MatrixXcd& U, Eigen::Index k) {
  const Complex a = S(k, k);
  const Complex b = S(k, k + 1);
  const Complex c = S(k + 1, k + 1);
  if (a == c) return;  // equal eigenvalues: the order is already the same
  const Complex x1 = b;
  const Complex x2 = c - a;
  const double norm = std::hypot(std::abs(x1), std::abs(x2));
  // G = [[g11, g12], [g21, g22]] = [[x1, −conj(x2)], [x2, conj(x1)]] / ‖x‖, unitary.
  const Complex g11 = x1 / norm;
  const Complex g21 = x2 / norm;
  const Complex g12 = -std::conj(g21);
  const Complex g22 = std::conj(g11);
  const Eigen::Index n = S.rows();
  // Rows k, k+1 ← Gᴴ · rows (columns k.. only: the rest is zero).
  for (Eigen::Index j = k; j < n; ++j) {
    const Complex top = S(k, j);
    const Complex bottom = S(k + 1, j);
    S(k, j) = std::conj(g11) * top + std::conj(g21) * bottom;
    S(k + 1, j) = std::conj(g12) * top + std::conj(g22) * bottom;
  }
  // Columns k, k+1 ← columns · G (rows ..k+1 only), and likewise for U (every row).
  const auto rotate_columns = [&](Eigen::MatrixXcd& X, Eigen::Index rows) {
    for (Eigen::Index i = 0; i < rows; ++i) {
      const Complex left = X(i, k);
      const Complex right = X(i, k + 1);
      X(i, k) = left * g11 + right * g21;
      X(i, k + 1) = left * g12 + right * g22;
    }
  };
  rotate_columns(S, k + 2);
  rotate_columns(U, U.rows());
  S(k + 1, k) = 0.0;
  S(k, k) = c;  // the eigenvalues exactly as they were, only exchanged
  S(k + 1, k + 1) = a;
}

}  // namespace

OrderedSchur ordered_complex_schur(const Matrix& T,
                                   const std::function<bool(std::complex<double>)>& select) {
  if (T.rows() != T.cols()) throw std::invalid_argument("ordered_complex_schur: T must be square");
  const Eigen::ComplexSchur<Eigen::MatrixXcd> schur(T.cast<Complex>(), true);
  if (schur.info() != Eigen::Success) {
    throw std::runtime_error("ordered_complex_schur: the Schur iteration did not converge");
  }
  OrderedSchur result{schur.matrixT(), schur.matrixU(), 0};
  const Eigen::Index n = T.rows();
  // Decide once from the unordered diagonal; a swap keeps the eigenvalues bit for bit, so the
  // flags move with them and the predicate is never re-evaluated on a rounded value.
  std::vector<unsigned char> chosen(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    chosen[static_cast<std::size_t>(i)] = select(result.S(i, i)) ? 1 : 0;
  }
  // Each selected eigenvalue, in order, bubbles up to the end of the selected block.
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!chosen[static_cast<std::size_t>(i)]) continue;
    for (Eigen::Index k = i; k > result.selected; --k) {
      swap_adjacent(result.S, result.U, k - 1);
      std::swap(chosen[static_cast<std::size_t>(k - 1)], chosen[static_cast<std::size_t>(k)]);
    }
    ++result.selected;
  }
  return result;
}

}  // namespace ncsmac
