// Tests for src/control/remote_estimator.cpp: the controller's estimate of paper eq.
// estimator, x̂[t] = A^Δ x[ν] + Σ_{q=1..Δ} A^{q−1} B u[t−q], Δ = t − ν(t), ν(t) < t.
// The central check is eq. estimationerror: in a closed loop with random delays and losses,
// x[t] − x̂[t] = Σ_{d=1..Δ} A^{d−1} w[t−d] for the Δ the estimator reports.
#include "ncsmac/control/remote_estimator.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <map>
#include <stdexcept>
#include <vector>

#include "ncsmac/control/inverted_pendulum.hpp"
#include "ncsmac/control/lqr.hpp"
#include "ncsmac/control/plant.hpp"
#include "ncsmac/core/config_error.hpp"
#include "ncsmac/core/random_stream.hpp"

namespace ncsmac {
namespace {

constexpr std::uint64_t kSeed = 4242;

double max_abs(const Vector& v) { return v.size() == 0 ? 0.0 : v.cwiseAbs().maxCoeff(); }

// A random 3-state, 2-input system with ρ(A) = 1.15 (open-loop unstable), full Σ.
LtiSystem random_system() {
  RandomStream rng(kSeed, StreamPurpose::test, 100);
  Matrix A(3, 3), B(3, 2), G(3, 3);
  for (Eigen::Index i = 0; i < 3; ++i) {
    for (Eigen::Index j = 0; j < 3; ++j) {
      A(i, j) = rng.normal();
      G(i, j) = 0.3 * rng.normal();
    }
    for (Eigen::Index j = 0; j < 2; ++j) B(i, j) = rng.normal();
  }
  A *= 1.15 / spectral_radius(A);
  return LtiSystem(A, B, G * G.transpose(), Matrix::Identity(3, 3), Matrix::Identity(2, 2));
}

LtiSystem pendulum_system() {
  return LtiSystem(paper_pendulum_A(), paper_pendulum_B(), paper_pendulum_sigma(),
                   paper_pendulum_Q(), paper_pendulum_R());
}

// Σ_{d=1..Δ} A^{d−1} w[t−d] (eq. estimationerror), evaluated directly from the noise record.
Vector error_from_noise(const Matrix& A, const std::vector<Vector>& noise, Step t, Step age) {
  Vector sum = Vector::Zero(A.rows());
  Matrix power = Matrix::Identity(A.rows(), A.rows());
  for (Step d = 1; d <= age; ++d) {
    sum += power * noise[static_cast<std::size_t>(t - d)];
    power = A * power;
  }
  return sum;
}

struct LoopStatistics {
  int accepted = 0;
  int rejected = 0;  // offers of updates not fresher than the one held
  Step max_age = 0;
};

// Closed loop u = −L x̂ over `steps` periods. Each update (t, x[t]) is lost (5 %, or during an
// outage of 10..60 periods, started with probability 1 %) or delivered before the estimate
// of period t + d, d uniform in 1..6, so later updates often overtake earlier ones; 5 % of
// the delivered updates are delivered twice. Checks eq. estimationerror at every period.
LoopStatistics run_random_aoi_loop(const LtiSystem& system, std::uint64_t seed, Step steps) {
  const LqrDesign design = design_lqr(system);
  const Matrix& A = system.A();
  const Vector x0 = Vector::LinSpaced(system.state_dim(), 0.01, 0.02);
  Plant plant(system, NoiseStream(seed, 0), x0);
  RemoteEstimator estimator(A, system.B(), 0, x0);
  RandomStream network(seed, StreamPurpose::medium, 0);
  std::multimap<Step, std::pair<Step, Vector>> in_flight;  // delivery period → (ν, x[ν])
  std::vector<Vector> noise;                              // noise[s] = w[s]
  Step freshest = 0;  // the test's own record of ν(t): the largest ν offered so far
  int outage_left = 0;
  LoopStatistics stats;
  for (Step t = 0; t < steps; ++t) {
    const Vector x = plant.state();
    for (auto it = in_flight.begin(); it != in_flight.end() && it->first <= t;) {
      const bool fresher = it->second.first > freshest;
      EXPECT_EQ(estimator.offer(it->second.first, it->second.second), fresher)
          << "t=" << t << " nu=" << it->second.first;
      if (fresher) {
        freshest = it->second.first;
        ++stats.accepted;
      } else {
        ++stats.rejected;
      }
      it = in_flight.erase(it);
    }
    EXPECT_EQ(estimator.freshest_step(), freshest);
    const Vector estimate = estimator.estimate(t);
    const Step age = estimator.age();
    EXPECT_EQ(age, t - freshest) << "t=" << t;
    stats.max_age = std::max(stats.max_age, age);
    const Vector expected = error_from_noise(A, noise, t, age);
    const double scale = std::max({max_abs(x), max_abs(estimate), max_abs(expected)});
    // Relative 1e-9: x and x̂ are each computed with O(Δ) rounded products of O(‖x‖)
    // terms; their difference is exact up to ~Δ·ρ(A)^Δ·ε·scale ≪ 1e-9·scale.
    EXPECT_LE(max_abs((x - estimate) - expected), 1e-9 * scale) << "t=" << t << " age=" << age;
    const Vector u = -design.L * estimate;
    estimator.apply_input(t, u);
    plant.advance(u);
    noise.push_back(plant.last_noise());

    if (outage_left > 0) {
      --outage_left;
    } else if (network.bernoulli(0.01)) {
      outage_left = 10 + static_cast<int>(network.below(51));
    } else if (!network.bernoulli(0.05)) {
      const Step delay = 1 + static_cast<Step>(network.below(6));
      in_flight.emplace(t + delay, std::make_pair(t, x));
      if (network.bernoulli(0.05)) {
        in_flight.emplace(t + delay + static_cast<Step>(network.below(3)), std::make_pair(t, x));
      }
    }
  }
  return stats;
}

TEST(RemoteEstimator, EstimationErrorIsSumOfUnseenNoisePendulum) {
  const LoopStatistics stats = run_random_aoi_loop(pendulum_system(), kSeed, 3000);
  // The pattern must actually exercise out-of-order and long-outage cases (ring buffer
  // growth beyond its initial 8 entries).
  EXPECT_GT(stats.accepted, 1000);
  EXPECT_GT(stats.rejected, 100);
  EXPECT_GT(stats.max_age, 40);
}

TEST(RemoteEstimator, EstimationErrorIsSumOfUnseenNoiseRandomSystem) {
  const LoopStatistics stats = run_random_aoi_loop(random_system(), kSeed + 1, 3000);
  EXPECT_GT(stats.accepted, 1000);
  EXPECT_GT(stats.rejected, 100);
  EXPECT_GT(stats.max_age, 40);
}

TEST(RemoteEstimator, BeforeAnyUpdateEstimateIsOpenLoopPrediction) {
  // ν = 0: x̂[t] = A^t x0 + Σ_{s=0..t−1} A^{t−1−s} B u[s], evaluated with explicit powers.
  const LtiSystem system = random_system();
  const Matrix& A = system.A();
  const Matrix& B = system.B();
  const Vector x0{{1.0, -0.5, 0.25}};
  RemoteEstimator estimator(A, B, 0, x0);
  std::vector<Vector> inputs;
  for (Step t = 0; t <= 30; ++t) {
    const Vector& estimate = estimator.estimate(t);
    Matrix power = Matrix::Identity(3, 3);  // A^{t−1−s} for s = t−1 down to 0
    Vector expected = Vector::Zero(3);
    for (Step s = t - 1; s >= 0; --s) {
      expected += power * B * inputs[static_cast<std::size_t>(s)];
      power = A * power;
    }
    expected += power * x0;  // power = A^t now
    ASSERT_LE(max_abs(estimate - expected), 1e-12 * std::max(1.0, max_abs(expected))) << t;
    ASSERT_EQ(estimator.age(), t);
    const Vector u{{std::cos(0.3 * static_cast<double>(t)), 0.5 - 0.1 * static_cast<double>(t)}};
    estimator.apply_input(t, u);
    inputs.push_back(u);
  }
}

TEST(RemoteEstimator, StepsWithoutInputCountAsZero) {
  const Matrix A = (Matrix(2, 2) << 1.1, 0.2, 0.0, 0.9).finished();
  const Matrix B = (Matrix(2, 1) << 0.0, 1.0).finished();
  const Vector x0{{1.0, 2.0}};
  RemoteEstimator estimator(A, B, 0, x0);
  estimator.estimate(0);
  const Vector u0 = Vector::Constant(1, 3.0);
  estimator.apply_input(0, u0);
  // No input recorded for 1 and 2: x̂[3] = A³ x0 + A² B u0.
  const Vector expected = A * A * A * x0 + A * A * B * u0;
  EXPECT_LE(max_abs(estimator.estimate(3) - expected), 1e-13 * max_abs(expected));
  EXPECT_EQ(estimator.age(), 3);
}

TEST(RemoteEstimator, ReproducesPapersAoIExample) {
  // Paper Fig. "Example evolution of AoI": ν(t) = 0 for t ≤ 4, x[3] received before u[5],
  // x[5] before u[6], x[14] before u[15], x[19] before u[20]; Δ[1..21] as plotted.
  const std::vector<Step> plotted = {1, 2, 3, 4, 2, 1, 2, 3, 4, 5, 6,
                                     7, 8, 9, 1, 2, 3, 4, 5, 1, 2};
  const std::map<Step, Step> received_before = {{5, 3}, {6, 5}, {15, 14}, {20, 19}};
  RemoteEstimator estimator(Matrix::Constant(1, 1, 1.2), Matrix::Ones(1, 1), 0, Vector::Zero(1));
  estimator.estimate(0);
  for (Step t = 1; t <= 21; ++t) {
    if (const auto it = received_before.find(t); it != received_before.end()) {
      EXPECT_TRUE(estimator.offer(it->second, Vector::Constant(1, static_cast<double>(t))));
    }
    estimator.estimate(t);
    EXPECT_EQ(estimator.age(), plotted[static_cast<std::size_t>(t - 1)]) << "t=" << t;
    estimator.apply_input(t, Vector::Zero(1));
  }
}

TEST(RemoteEstimator, OlderAndEqualUpdatesAreIgnored) {
  const Matrix A = Matrix::Constant(1, 1, 1.2);
  const Matrix B = Matrix::Ones(1, 1);
  RemoteEstimator estimator(A, B, 0, Vector::Zero(1));
  for (Step t = 0; t < 10; ++t) {
    estimator.estimate(t);
    estimator.apply_input(t, Vector::Constant(1, 0.1 * static_cast<double>(t)));
  }
  EXPECT_TRUE(estimator.offer(7, Vector::Constant(1, 5.0)));
  EXPECT_FALSE(estimator.offer(7, Vector::Constant(1, -100.0)));  // equally old
  EXPECT_FALSE(estimator.offer(4, Vector::Constant(1, -100.0)));  // older
  EXPECT_FALSE(estimator.offer(0, Vector::Constant(1, -100.0)));  // the initial state's step
  EXPECT_EQ(estimator.freshest_step(), 7);
  // x̂[10] from x[7] = 5 and u[7..9] = 0.7, 0.8, 0.9.
  const double expected = 1.2 * (1.2 * (1.2 * 5.0 + 0.7) + 0.8) + 0.9;
  EXPECT_NEAR(estimator.estimate(10)(0), expected, 1e-13);
  EXPECT_EQ(estimator.age(), 3);
  EXPECT_EQ(estimator.estimate_step(), 10);
  // Estimating the same step again is idempotent.
  EXPECT_NEAR(estimator.estimate(10)(0), expected, 1e-13);
}

TEST(RemoteEstimator, UpdateNotOlderThanTheEstimateStepIsALogicError) {
  // Paper: ν(t) < t; an update generated at t cannot inform u[t].
  RemoteEstimator estimator(Matrix::Constant(1, 1, 1.1), Matrix::Ones(1, 1), 0, Vector::Zero(1));
  estimator.estimate(0);
  estimator.apply_input(0, Vector::Zero(1));
  estimator.estimate(1);
  estimator.apply_input(1, Vector::Zero(1));
  ASSERT_TRUE(estimator.offer(2, Vector::Constant(1, 1.0)));  // ν = t = 2
  EXPECT_THROW(estimator.estimate(2), std::logic_error);
  ASSERT_TRUE(estimator.offer(4, Vector::Constant(1, 2.0)));  // ν = 4 > t = 3
  EXPECT_THROW(estimator.estimate(3), std::logic_error);
  EXPECT_THROW(estimator.estimate(4), std::logic_error);
  // Once t > ν the estimate is A x[4] (+ B·0): usable again.
  EXPECT_NEAR(estimator.estimate(5)(0), 1.1 * 2.0, 1e-15);
  EXPECT_EQ(estimator.age(), 1);
}

TEST(RemoteEstimator, MisuseIsRejected) {
  RemoteEstimator estimator(Matrix::Identity(2, 2), Matrix::Ones(2, 1), 0, Vector::Zero(2));
  estimator.estimate(3);
  EXPECT_THROW(estimator.estimate(2), std::logic_error);           // backwards in time
  EXPECT_THROW(estimator.apply_input(2, Vector::Zero(1)), std::logic_error);  // not the last step
  EXPECT_THROW(estimator.apply_input(3, Vector::Zero(2)), ModelError);        // wrong size
  EXPECT_THROW(estimator.offer(1, Vector::Zero(3)), ModelError);              // wrong size
  EXPECT_THROW(RemoteEstimator(Matrix::Identity(2, 2), Matrix::Ones(2, 1), 0, Vector::Zero(3)),
               ModelError);
}

}  // namespace
}  // namespace ncsmac
