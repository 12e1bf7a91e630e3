// Tests for src/control/loop_metrics.cpp: the KPI accumulators of the paper's evaluation
// (eqs. meanAoI, simMSE, simLQG): only t = 501..2500 counts, means over the window,
// network-wide means over loops, and the LQG stage cost xᵀQx + uᵀRu.
#include "ncsmac/control/loop_metrics.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <vector>

namespace ncsmac {
namespace {

// A sample whose fields are distinct functions of t, so a mix-up between them shows.
LoopStepSample sample_at(Step t, double offset = 0.0) {
  LoopStepSample s;
  s.age = t % 7 + 1;
  const double x = static_cast<double>(t);
  s.mse = 2.0 * x + offset;
  s.nmse = 0.5 * x + offset;
  s.estimation_error_sq = x * x + offset;
  s.lqg_cost = 3.0 + offset;
  return s;
}

TEST(EvaluationWindow, DefaultIsThePapersWindow) {
  // Paper: "the evaluation of each metric starts after the 500-th discrete time step and
  // ends with the 2500-th time step" (eq. meanAoI's 1/2000).
  const EvaluationWindow w;
  EXPECT_EQ(w.first, 501);
  EXPECT_EQ(w.last, 2500);
  EXPECT_EQ(w.length(), 2000);
  EXPECT_FALSE(w.contains(500));
  EXPECT_TRUE(w.contains(501));
  EXPECT_TRUE(w.contains(2500));
  EXPECT_FALSE(w.contains(2501));
  EXPECT_FALSE(w.contains(0));
  EXPECT_EQ((EvaluationWindow{10, 9}.length()), 0);
  EXPECT_EQ((EvaluationWindow{3, 3}.length()), 1);
}

TEST(LoopMetrics, NoSamplesGiveNaN) {
  const LoopMetrics m;
  EXPECT_EQ(m.samples(), 0);
  EXPECT_TRUE(std::isnan(m.mean_aoi()));
  EXPECT_TRUE(std::isnan(m.mean_mse()));
  EXPECT_TRUE(std::isnan(m.mean_nmse()));
  EXPECT_TRUE(std::isnan(m.mean_estimation_error_sq()));
  EXPECT_TRUE(std::isnan(m.mean_lqg_cost()));
  EXPECT_EQ(m.max_aoi(), 0);
}

TEST(LoopMetrics, SamplesOutsideTheWindowAreIgnored) {
  LoopMetrics m;
  m.record(500, sample_at(500));
  m.record(2501, sample_at(2501));
  m.record(-3, sample_at(-3));
  EXPECT_EQ(m.samples(), 0);
  EXPECT_TRUE(std::isnan(m.mean_aoi()));
}

TEST(LoopMetrics, MeansOverThePapersWindow) {
  // Record t = 0..2999; only 501..2500 count. Hand sums over that window:
  //   Σ t = (501 + 2500)·2000/2 = 3 001 000, so mean t = 1500.5,
  //   Σ t² = S(2500) − S(500) with S(n) = n(n+1)(2n+1)/6,
  //   age = t mod 7 + 1: 2000 = 285·7 + 5 steps; t = 501 ≡ 4 (mod 7), so the leftover five
  //   steps have t mod 7 = 4, 5, 6, 0, 1 → ages 5, 6, 7, 1, 2; Σ age = 285·28 + 21.
  LoopMetrics m;
  for (Step t = 0; t < 3000; ++t) m.record(t, sample_at(t));
  EXPECT_EQ(m.samples(), 2000);
  const auto S = [](double n) { return n * (n + 1) * (2 * n + 1) / 6; };
  EXPECT_DOUBLE_EQ(m.mean_mse(), 2.0 * 1500.5);
  EXPECT_DOUBLE_EQ(m.mean_nmse(), 0.5 * 1500.5);
  EXPECT_DOUBLE_EQ(m.mean_estimation_error_sq(), (S(2500) - S(500)) / 2000.0);
  EXPECT_DOUBLE_EQ(m.mean_lqg_cost(), 3.0);
  EXPECT_DOUBLE_EQ(m.mean_aoi(), (285.0 * 28.0 + 21.0) / 2000.0);
  EXPECT_EQ(m.max_aoi(), 7);
}

TEST(LoopMetrics, MaxAgeOnlyCountsTheWindow) {
  LoopMetrics m(EvaluationWindow{10, 20});
  LoopStepSample s;
  s.age = 100;
  m.record(9, s);  // outside: ignored
  s.age = 4;
  m.record(10, s);
  s.age = 9;
  m.record(20, s);
  s.age = 50;
  m.record(21, s);  // outside
  EXPECT_EQ(m.max_aoi(), 9);
  EXPECT_DOUBLE_EQ(m.mean_aoi(), 6.5);
  EXPECT_EQ(m.window().first, 10);
  EXPECT_EQ(m.window().last, 20);
}

TEST(LoopMetrics, MeansGatherTheAccessorsAndAreNanWithoutSamples) {
  LoopMetrics m(EvaluationWindow{1, 3});
  EXPECT_TRUE(std::isnan(m.means().mean_aoi));
  EXPECT_TRUE(std::isnan(m.means().mean_lqg_cost));
  for (Step t = 1; t <= 3; ++t) m.record(t, sample_at(t, 2.0 * static_cast<double>(t)));
  const KpiMeans means = m.means();
  EXPECT_EQ(means.mean_aoi, m.mean_aoi());
  EXPECT_EQ(means.mean_mse, m.mean_mse());
  EXPECT_EQ(means.mean_nmse, m.mean_nmse());
  EXPECT_EQ(means.mean_estimation_error_sq, m.mean_estimation_error_sq());
  EXPECT_EQ(means.mean_lqg_cost, m.mean_lqg_cost());
  EXPECT_EQ(means.max_aoi, m.max_aoi());
  EXPECT_NE(means.mean_mse, means.mean_lqg_cost);  // the fields are not one value repeated
}

TEST(NetworkMetrics, MeanOverLoopsEqualsDoubleSumOfThePaper) {
  // Eq. meanAoI: 1/(T·N) Σ_t Σ_i Δ_i[t]. With a shared window the per-loop means average
  // with equal weight; check against the double sum directly.
  const EvaluationWindow window{1, 100};
  std::vector<LoopMetrics> loops(3, LoopMetrics(window));
  double age_sum = 0, mse_sum = 0, nmse_sum = 0, error_sum = 0, lqg_sum = 0;
  Step max_age = 0;
  for (std::size_t i = 0; i < loops.size(); ++i) {
    for (Step t = 1; t <= 100; ++t) {
      LoopStepSample s = sample_at(t + static_cast<Step>(3 * i), 10.0 * static_cast<double>(i));
      s.age += static_cast<Step>(i) * 5;
      loops[i].record(t, s);
      age_sum += static_cast<double>(s.age);
      mse_sum += s.mse;
      nmse_sum += s.nmse;
      error_sum += s.estimation_error_sq;
      lqg_sum += s.lqg_cost;
      max_age = std::max(max_age, s.age);
    }
  }
  const KpiMeans net = network_metrics(loops);
  const double n = 3.0 * 100.0;
  EXPECT_DOUBLE_EQ(net.mean_aoi, age_sum / n);
  EXPECT_DOUBLE_EQ(net.mean_mse, mse_sum / n);
  EXPECT_DOUBLE_EQ(net.mean_nmse, nmse_sum / n);
  EXPECT_DOUBLE_EQ(net.mean_estimation_error_sq, error_sum / n);
  EXPECT_DOUBLE_EQ(net.mean_lqg_cost, lqg_sum / n);
  EXPECT_EQ(net.max_aoi, max_age);
  EXPECT_EQ(net.max_aoi, 17);  // loop 2: ages up to 7 + 10
}

TEST(NetworkMetrics, LoopsWeighEqually) {
  LoopMetrics a(EvaluationWindow{1, 2});
  LoopMetrics b(EvaluationWindow{1, 2});
  LoopStepSample s;
  s.lqg_cost = 1.0;
  a.record(1, s);
  a.record(2, s);
  s.lqg_cost = 5.0;
  b.record(1, s);
  b.record(2, s);
  const std::vector<LoopMetrics> loops = {a, b};
  EXPECT_DOUBLE_EQ(network_metrics(loops).mean_lqg_cost, 3.0);
}

TEST(LqgStageCost, HandComputation) {
  // Q = [[2, 1], [1, 3]], x = [1, −2]: xᵀQx = 2·1 + 2·1·(1·−2) + 3·4 = 10.
  // R = [[4, −1], [−1, 2]], u = [0.5, 1]: uᵀRu = 4·0.25 + 2·(−1)·0.5 + 2·1 = 2. Total 12.
  const Matrix Q = (Matrix(2, 2) << 2, 1, 1, 3).finished();
  const Matrix R = (Matrix(2, 2) << 4, -1, -1, 2).finished();
  EXPECT_DOUBLE_EQ(lqg_stage_cost(Q, R, Vector{{1.0, -2.0}}, Vector{{0.5, 1.0}}), 12.0);
  // The paper's scalar loops: Q = 100, R = 1; x = 0.5, u = −2 → 25 + 4.
  EXPECT_DOUBLE_EQ(lqg_stage_cost(Matrix::Constant(1, 1, 100.0), Matrix::Constant(1, 1, 1.0),
                                  Vector::Constant(1, 0.5), Vector::Constant(1, -2.0)),
                   29.0);
  // The pendulum's weights ignore the velocities: Q = diag(5000, 0, 100, 0).
  const Matrix Qp = Vector{{5000.0, 0.0, 100.0, 0.0}}.asDiagonal();
  EXPECT_DOUBLE_EQ(lqg_stage_cost(Qp, Matrix::Constant(1, 1, 1.0), Vector{{0.1, 7.0, 0.2, -9.0}},
                                  Vector::Constant(1, 3.0)),
                   5000.0 * 0.01 + 100.0 * 0.04 + 9.0);
}

}  // namespace
}  // namespace ncsmac
