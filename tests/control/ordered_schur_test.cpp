// Tests for src/control/ordered_schur.cpp: T = U S Uᴴ with U unitary, S upper triangular,
// the selected eigenvalues first, and the first columns of U spanning their invariant
// subspace, on matrices whose eigenvalues are known by construction.
#include "ncsmac/control/ordered_schur.hpp"

#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>
#include <vector>

#include "ncsmac/core/random_stream.hpp"

namespace ncsmac {
namespace {

using Complex = std::complex<double>;

// V D V⁻¹ for a random (fixed-seed) V: real D with the given real eigenvalues and 2×2 blocks
// [[a, −b], [b, a]] for the pairs a ± bi.
Matrix with_spectrum(const std::vector<double>& real, const std::vector<Complex>& pairs,
                     std::uint64_t seed) {
  const auto n = static_cast<Eigen::Index>(real.size() + 2 * pairs.size());
  Matrix D = Matrix::Zero(n, n);
  Eigen::Index k = 0;
  for (const double r : real) {
    D(k, k) = r;
    ++k;
  }
  for (const Complex p : pairs) {
    D.block(k, k, 2, 2) << p.real(), -p.imag(), p.imag(), p.real();
    k += 2;
  }
  RandomStream rng(seed, StreamPurpose::plant_noise, 1, 0);
  Matrix V(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) V(i, j) = rng.uniform01() - 0.5;
  }
  V += Matrix::Identity(n, n);  // keeps V well conditioned
  return V * D * V.inverse();
}

void expect_ordered(const Matrix& T, const OrderedSchur& f, Eigen::Index selected_expected,
                    const std::function<bool(Complex)>& select) {
  const Eigen::Index n = T.rows();
  // 1e-12 relative: every step is a unitary rotation, so the backward error is a small
  // multiple of ε‖T‖ (n² rotations at most here, ε ≈ 2.2e-16).
  const double scale = std::max(1.0, T.norm());
  EXPECT_EQ(f.selected, selected_expected);
  EXPECT_LT((f.U.adjoint() * f.U - Eigen::MatrixXcd::Identity(n, n)).norm(), 1e-12);
  EXPECT_LT((f.U * f.S * f.U.adjoint() - T.cast<Complex>()).norm(), 1e-12 * scale);
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = j + 1; i < n; ++i) EXPECT_EQ(f.S(i, j), Complex(0.0)) << i << j;
  }
  for (Eigen::Index i = 0; i < n; ++i) EXPECT_EQ(select(f.S(i, i)), i < f.selected) << i;
  // The first k columns span an invariant subspace: T U₁ = U₁ S₁₁.
  const Eigen::Index k = f.selected;
  const Eigen::MatrixXcd U1 = f.U.leftCols(k);
  EXPECT_LT((T.cast<Complex>() * U1 - U1 * f.S.topLeftCorner(k, k)).norm(), 1e-12 * scale);
}

// The sorted moduli of S's diagonal entries from `first`, `count` of them.
std::vector<double> moduli(const Eigen::MatrixXcd& S, Eigen::Index first, Eigen::Index count) {
  std::vector<double> out;
  for (Eigen::Index i = first; i < first + count; ++i) out.push_back(std::abs(S(i, i)));
  std::sort(out.begin(), out.end());
  return out;
}

TEST(OrderedSchur, StableEigenvaluesFirst) {
  // Eigenvalues 2, −0.5, 3, 0.25, 0, 1.5 ± 0.5i, 0.3 ± 0.6i: the stable ones (|λ| < 1) are
  // 0, −0.5, 0.25 and the pair 0.3 ± 0.6i (|λ| ≈ 0.67), five of nine.
  const Matrix T = with_spectrum({2.0, -0.5, 3.0, 0.25, 0.0}, {{1.5, 0.5}, {0.3, 0.6}}, 7);
  const auto stable = [](Complex l) { return std::abs(l) < 1.0; };
  const OrderedSchur f = ordered_complex_schur(T, stable);
  expect_ordered(T, f, 5, stable);
  const std::vector<double> first = moduli(f.S, 0, 5);
  const double pair = std::abs(Complex(0.3, 0.6));
  const std::vector<double> expected = {0.0, 0.25, 0.5, pair, pair};
  for (std::size_t i = 0; i < first.size(); ++i) EXPECT_NEAR(first[i], expected[i], 1e-12);
}

TEST(OrderedSchur, AnySelectionAndTheTrivialOnes) {
  const Matrix T = with_spectrum({0.1, 5.0, -2.0, 0.7, 1.2, -0.05}, {{0.0, 2.0}}, 11);
  const auto large = [](Complex l) { return std::abs(l) > 1.0; };
  expect_ordered(T, ordered_complex_schur(T, large), 5, large);
  const auto none = [](Complex) { return false; };
  expect_ordered(T, ordered_complex_schur(T, none), 0, none);
  const auto all = [](Complex) { return true; };
  expect_ordered(T, ordered_complex_schur(T, all), 8, all);
  const auto upper_half = [](Complex l) { return l.imag() > 0.5; };
  expect_ordered(T, ordered_complex_schur(T, upper_half), 1, upper_half);
}

TEST(OrderedSchur, AlreadyTriangularNeedsOnlySwaps) {
  // Upper triangular T: the eigenvalues are its diagonal; selecting the last one moves it to
  // the top by three swaps, and the others keep their order.
  Matrix T(4, 4);
  T << 4.0, 1.0, 2.0, 3.0,  //
      0.0, 3.0, 1.0, 2.0,   //
      0.0, 0.0, 2.0, 1.0,   //
      0.0, 0.0, 0.0, 0.5;
  const auto small = [](Complex l) { return std::abs(l) < 1.0; };
  const OrderedSchur f = ordered_complex_schur(T, small);
  expect_ordered(T, f, 1, small);
  EXPECT_NEAR(f.S(0, 0).real(), 0.5, 1e-14);
}

TEST(OrderedSchur, RejectsANonSquareMatrix) {
  EXPECT_THROW(ordered_complex_schur(Matrix::Zero(2, 3), [](Complex) { return true; }),
               std::invalid_argument);
}

}  // namespace
}  // namespace ncsmac
