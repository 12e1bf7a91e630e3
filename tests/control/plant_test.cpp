// Tests for src/control/plant.cpp: the plant of paper eq. statespace,
//   x[t+1] = A x[t] + B u[t] + w[t],  w[t] ~ N(0, Σ),
// with the noise drawn as F z, F Fᵀ = Σ (noise_factor), z standard normal.
#include "ncsmac/control/plant.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <string>

#include "ncsmac/control/inverted_pendulum.hpp"
#include "ncsmac/core/config_error.hpp"

namespace ncsmac {
namespace {

constexpr std::uint64_t kSeed = 777;

Matrix full_covariance() {
  Matrix G(3, 3);
  G << 1.0, 0.5, 0.0,  //
      -0.3, 0.8, 0.2,  //
      0.4, 0.0, 1.2;
  return G * G.transpose();
}

LtiSystem system_with_sigma(const Matrix& sigma) {
  const auto n = sigma.rows();
  Matrix A = Matrix::Identity(n, n) * 0.9;
  A(0, n - 1) = 0.3;
  return LtiSystem(A, Matrix::Ones(n, 1), sigma, Matrix::Identity(n, n), Matrix::Identity(1, 1));
}

// ‖F Fᵀ − Σ‖_max relative to ‖Σ‖_max. LDLᵀ with pivoting is backward stable for
// semi-definite Σ: the reconstruction error is a few n·ε; 1e-13 leaves a wide margin.
double factor_error(const Matrix& sigma) {
  const Matrix F = noise_factor(sigma);
  const double scale = std::max(sigma.cwiseAbs().maxCoeff(), 1e-300);
  return (F * F.transpose() - sigma).cwiseAbs().maxCoeff() / scale;
}

TEST(NoiseFactor, ReproducesDiagonalFullAndSingularCovariances) {
  EXPECT_LT(factor_error(Vector{{1.0, 4.0, 0.25}}.asDiagonal()), 1e-13);
  EXPECT_LT(factor_error(paper_pendulum_sigma()), 1e-13);
  EXPECT_LT(factor_error(full_covariance()), 1e-13);
  const Vector v{{0.6, -1.2, 0.3}};
  EXPECT_LT(factor_error(v * v.transpose()), 1e-13);  // rank 1
  const Vector u{{1.0, 0.0, 2.0}};
  EXPECT_LT(factor_error(v * v.transpose() + u * u.transpose()), 1e-13);  // rank 2
  EXPECT_EQ(noise_factor(Matrix::Zero(2, 2)), Matrix::Zero(2, 2));
}

TEST(NoiseFactor, DiagonalCovarianceGivesItsSquareRoot) {
  // plant.hpp: "diagonal Σ gives F = √Σ", so that for the paper's diagonal Σ̃ each state
  // component is driven by its own standard normal z_i (w_i = √Σ_ii z_i).
  const Matrix sigma = Vector{{1.0, 4.0, 0.25}}.asDiagonal();
  const Matrix root = Vector{{1.0, 2.0, 0.5}}.asDiagonal();
  EXPECT_EQ(noise_factor(sigma), root);
  const Matrix pendulum = paper_pendulum_sigma();
  EXPECT_LT((noise_factor(pendulum) - Matrix(pendulum.cwiseSqrt())).cwiseAbs().maxCoeff(), 1e-18);
}

TEST(Plant, StartsAtInitialStateWithoutNoise) {
  const Vector x0{{1.0, -2.0, 0.5}};
  const Plant plant(system_with_sigma(full_covariance()),
                    NoiseStream(kSeed, 0), x0);
  EXPECT_EQ(plant.step(), 0);
  EXPECT_EQ(plant.state(), x0);
  EXPECT_EQ(plant.last_noise(), Vector::Zero(3));
}

TEST(Plant, RejectsWrongInitialStateSize) {
  try {
    Plant(system_with_sigma(full_covariance()), NoiseStream(kSeed, 0),
          Vector::Zero(2));
    FAIL() << "no exception";
  } catch (const ModelError& e) {
    EXPECT_EQ(e.field(), "initial_state");
  }
}

TEST(Plant, AdvanceFollowsStateSpaceEquation) {
  // x[t+1] = A x[t] + B u[t] + w[t] with w[t] = last_noise(), to rounding (the terms are
  // O(1) and summed once: 1e-14 relative).
  const LtiSystem system = system_with_sigma(full_covariance());
  Plant plant(system, NoiseStream(kSeed, 1), Vector{{0.1, 0.2, 0.3}});
  for (int t = 0; t < 200; ++t) {
    const Vector x = plant.state();
    const Vector u = Vector::Constant(1, std::sin(0.1 * t));
    plant.advance(u);
    const Vector expected = system.A() * x + system.B() * u + plant.last_noise();
    ASSERT_EQ(plant.step(), t + 1);
    ASSERT_LT((plant.state() - expected).cwiseAbs().maxCoeff(),
              1e-14 * std::max(1.0, expected.cwiseAbs().maxCoeff()))
        << t;
    ASSERT_GT(plant.last_noise().norm(), 0.0) << t;
  }
}

TEST(Plant, NoiseIsFactorTimesStandardNormalsOfItsStream) {
  // The plant copies the stream it is given and draws n standard normals per step.
  const Matrix sigma = full_covariance();
  const NoiseStream stream(kSeed, 2);
  NoiseStream replica = stream;
  Plant plant(system_with_sigma(sigma), stream, Vector::Zero(3));
  const Matrix F = noise_factor(sigma);
  for (int t = 0; t < 50; ++t) {
    plant.advance(Vector::Zero(1));
    Vector z(3);
    for (Eigen::Index i = 0; i < 3; ++i) z(i) = replica.normal();
    ASSERT_LT((plant.last_noise() - F * z).cwiseAbs().maxCoeff(), 1e-14) << t;
  }
}

TEST(Plant, SingularCovarianceNoiseStaysInItsRange) {
  // Σ = v vᵀ: every draw is a multiple of v. Σ = v vᵀ + u uᵀ: every draw is orthogonal to
  // v × u, the null vector of Σ. Checked relative to ‖w‖ at rounding level.
  const Vector v{{0.6, -1.2, 0.3}};
  const Vector u{{1.0, 0.0, 2.0}};
  Plant rank1(system_with_sigma(v * v.transpose()), NoiseStream(kSeed, 3),
              Vector::Zero(3));
  Plant rank2(system_with_sigma(v * v.transpose() + u * u.transpose()),
              NoiseStream(kSeed, 4), Vector::Zero(3));
  const Eigen::Vector3d null = Eigen::Vector3d(v).cross(Eigen::Vector3d(u)).normalized();
  for (int t = 0; t < 1000; ++t) {
    rank1.advance(Vector::Zero(1));
    rank2.advance(Vector::Zero(1));
    const Vector& w1 = rank1.last_noise();
    const Vector off_line = w1 - (v.dot(w1) / v.squaredNorm()) * v;
    ASSERT_LE(off_line.norm(), 1e-14 * w1.norm()) << t;
    const Vector& w2 = rank2.last_noise();
    ASSERT_LE(std::abs(null.dot(Eigen::Vector3d(w2))), 1e-14 * w2.norm()) << t;
  }
}

TEST(Plant, NoiseHasZeroMeanAndCovarianceSigma) {
  // 200000 draws of w ~ N(0, Σ), Σ full 3×3. With the mean known to be 0, the sample
  // second moment S_ij = (1/N) Σ w_i w_j has Var(w_i w_j) = Σ_ii Σ_jj + Σ_ij² (Isserlis), so
  // its standard error is √((Σ_ii Σ_jj + Σ_ij²)/N); the sample mean has SE √(Σ_ii/N). Each
  // entry must lie within 5 SE (false alarm ≈ 6e-7 per entry).
  constexpr int kN = 200000;
  const Matrix sigma = full_covariance();
  Plant plant(system_with_sigma(sigma), NoiseStream(kSeed, 5),
              Vector::Zero(3));
  Vector sum = Vector::Zero(3);
  Matrix second = Matrix::Zero(3, 3);
  for (int i = 0; i < kN; ++i) {
    plant.advance(Vector::Zero(1));
    const Vector& w = plant.last_noise();
    for (Eigen::Index r = 0; r < 3; ++r) {
      sum(r) += w(r);
      for (Eigen::Index c = 0; c < 3; ++c) second(r, c) += w(r) * w(c);
    }
  }
  const double n = kN;
  for (Eigen::Index i = 0; i < 3; ++i) {
    EXPECT_NEAR(sum(i) / n, 0.0, 5.0 * std::sqrt(sigma(i, i) / n)) << i;
    for (Eigen::Index j = 0; j < 3; ++j) {
      const double se = std::sqrt((sigma(i, i) * sigma(j, j) + sigma(i, j) * sigma(i, j)) / n);
      EXPECT_NEAR(second(i, j) / n, sigma(i, j), 5.0 * se) << i << "," << j;
    }
  }
}

}  // namespace
}  // namespace ncsmac
