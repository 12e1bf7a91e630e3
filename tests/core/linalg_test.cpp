// Tests for src/core/linalg.cpp: spectral radius, finiteness, asymmetry and the smallest
// eigenvalue of the symmetric part, each against matrices whose answer is known in closed form.
#include "ncsmac/core/linalg.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <limits>

namespace ncsmac {
namespace {

constexpr double kTight = 1e-12;  // a few hundred ulps of O(1) eigenvalues: exact in practice

TEST(SpectralRadius, EmptyMatrixIsZero) { EXPECT_EQ(spectral_radius(Matrix(0, 0)), 0.0); }

TEST(SpectralRadius, ScalarIsAbsoluteValue) {
  EXPECT_EQ(spectral_radius(Matrix::Constant(1, 1, -1.2)), 1.2);
  EXPECT_EQ(spectral_radius(Matrix::Constant(1, 1, 0.5)), 0.5);
}

TEST(SpectralRadius, DiagonalIsLargestModulus) {
  const Matrix A = Vector{{0.3, -2.5, 1.7}}.asDiagonal();
  EXPECT_NEAR(spectral_radius(A), 2.5, kTight);
}

TEST(SpectralRadius, ComplexPairOfAScaledRotation) {
  // r·[cos θ, −sin θ; sin θ, cos θ] has eigenvalues r·e^{±iθ}: modulus r, no real eigenvalue.
  const double r = 1.1;
  const double theta = 0.7;
  Matrix A(2, 2);
  A << r * std::cos(theta), -r * std::sin(theta), r * std::sin(theta), r * std::cos(theta);
  EXPECT_NEAR(spectral_radius(A), r, kTight);
}

TEST(SpectralRadius, CompanionMatrixOfKnownPolynomial) {
  // (z − 2)(z + 3)(z − 0.5) = z³ + 0.5 z² − 6.5 z + 3: roots 2, −3, 0.5, so ρ = 3.
  Matrix C(3, 3);
  C << -0.5, 6.5, -3.0,  //
      1.0, 0.0, 0.0,     //
      0.0, 1.0, 0.0;
  EXPECT_NEAR(spectral_radius(C), 3.0, 1e-10);
}

TEST(SpectralRadius, NonNormalTriangular) {
  // Eigenvalues of a triangular matrix are its diagonal, however large the coupling.
  Matrix A(2, 2);
  A << 0.5, 100.0, 0.0, -0.9;
  EXPECT_NEAR(spectral_radius(A), 0.9, kTight);
}

TEST(AllFinite, DetectsNanAndInfinities) {
  Matrix m = Matrix::Ones(2, 3);
  EXPECT_TRUE(all_finite(m));
  EXPECT_TRUE(all_finite(Matrix(0, 0)));
  m(1, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(all_finite(m));
  m(1, 2) = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(all_finite(m));
  m(1, 2) = -std::numeric_limits<double>::infinity();
  EXPECT_FALSE(all_finite(m));
  m(1, 2) = std::numeric_limits<double>::max();
  EXPECT_TRUE(all_finite(m));
}

TEST(Asymmetry, IsLargestMismatchOfMirroredEntries) {
  EXPECT_EQ(asymmetry(Matrix(0, 0)), 0.0);
  Matrix S(3, 3);
  S << 1, 2, 3,  //
      2, 5, 6,   //
      3, 6, 9;
  EXPECT_EQ(asymmetry(S), 0.0);
  S(0, 2) = 3.5;  // |3.5 − 3| = 0.5
  S(2, 1) = 4.0;  // |6 − 4| = 2: the maximum
  EXPECT_EQ(asymmetry(S), 2.0);
}

TEST(MinSymmetricEigenvalue, DiagonalAndSymmetricPart) {
  EXPECT_EQ(min_symmetric_eigenvalue(Matrix(0, 0)), 0.0);
  EXPECT_NEAR(min_symmetric_eigenvalue(Vector{{2.0, -3.0, 0.5}}.asDiagonal()), -3.0, kTight);
  // [[1, 2], [0, 1]] has symmetric part [[1, 1], [1, 1]], eigenvalues 0 and 2; the
  // matrix itself has the double eigenvalue 1, so this checks the symmetric part is used.
  Matrix A(2, 2);
  A << 1, 2, 0, 1;
  EXPECT_NEAR(min_symmetric_eigenvalue(A), 0.0, kTight);
  // [[2, 1], [1, 2]]: eigenvalues 1 and 3.
  Matrix S(2, 2);
  S << 2, 1, 1, 2;
  EXPECT_NEAR(min_symmetric_eigenvalue(S), 1.0, kTight);
}

}  // namespace
}  // namespace ncsmac
