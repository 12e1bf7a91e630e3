// MaxWeightPolicy: its score r [(Δ̃+1) f(Δ̃+1) − f(1)] against Kadota et al. 2018's max-weight
// r Δ̃ (Δ̃ + 2) for f = Δ and against a scalar loop's geometric MSE, a beacon frame filled by
// hand-computed scores, logarithms past the MSE's overflow, and its needs.
#include "ncsmac/mac/max_weight_policy.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "ncsmac/mac/frame_schedule.hpp"
#include "scored_policy_testing.hpp"

namespace ncsmac::mac {
namespace {

using testing::scalar_model;
using testing::score_of;

TEST(MaxWeightPolicy, AgeMetricIsKadotasMaxWeight) {
  const MaxWeightPolicy policy(RankingMetric::age);
  for (const double r : {1.0, 0.7, 0.1, 1.25}) {
    for (Step h = 1; h <= 200; ++h) {
      const double hd = static_cast<double>(h);
      // exp(log(·)) of three logarithms: a few ulps.
      EXPECT_NEAR(score_of(policy, h, r) / (r * hd * (hd + 2.0)), 1.0, 1e-12) << h << " " << r;
    }
  }
}

// MSE(h) = (q^h − 1)/(q − 1), q = a² (eq. MSEage, σ = 1): score = r [(h+1) MSE(h+1) − 1].
TEST(MaxWeightPolicy, MseOfAScalarLoopIsTheGeometricClosedForm) {
  const MaxWeightPolicy policy(RankingMetric::mse);
  for (const double a : {0.9, 1.1, 1.2}) {
    const double q = a * a;
    const ErrorModel model = scalar_model(a);
    for (Step h = 1; h <= 100; ++h) {
      const double next = static_cast<double>(h + 1);
      const double expected = 0.6 * (next * (std::pow(q, next) - 1.0) / (q - 1.0) - 1.0);
      EXPECT_NEAR(score_of(policy, h, 0.6, &model) / expected, 1.0, 1e-11) << a << " " << h;
    }
  }
}

// The frame of tests/mac/whittle_index_policy_test.cpp, metric AoI, r = (0.5, 1, 1), score
// r Δ̃ (Δ̃ + 2):
//   slot        0            1           2          3          4           5
//   ages Δ̃     5 1 3        1 2 4       2 3 1      3 1 2      4 2 1       1 3 2
//   score       17.5 3 15    1.5 8 24    4 15 3     7.5 3 8    12 8 3      1.5 15 8
//   grant       1            3           2          3          1           2
TEST(MaxWeightPolicy, FillsABeaconFrameByHandComputedScores) {
  const std::vector<LoopView> frame_start{
      {1, 5, 0.5, nullptr}, {2, 1, 1.0, nullptr}, {3, 3, 1.0, nullptr}};
  MaxWeightPolicy policy(RankingMetric::age);
  EXPECT_EQ(greedy_schedule(frame_start, 6, policy, 0, 0), (Schedule{1, 3, 2, 3, 1, 2}));
}

TEST(MaxWeightPolicy, RanksPastTheOverflowOfTheMse) {
  const ErrorModel hard = scalar_model(1.2);
  MaxWeightPolicy policy(RankingMetric::nmse);
  ASSERT_TRUE(std::isinf(hard.mse(2100)));
  EXPECT_TRUE(std::isfinite(policy.log_score(LoopView{1, 2100, 0.9, &hard})));
  const std::vector<LoopView> views{{1, 2099, 0.9, &hard}, {2, 2100, 0.9, &hard}};
  EXPECT_EQ(policy.select(0, 0, views), 2);
}

TEST(MaxWeightPolicy, ZeroGainsTiesAndNeeds) {
  const ErrorModel noiseless = scalar_model(1.1, 0.0);
  const ErrorModel easy = scalar_model(1.0);
  MaxWeightPolicy policy(RankingMetric::mse);
  constexpr double minus_infinity = -std::numeric_limits<double>::infinity();
  EXPECT_EQ(policy.log_score(LoopView{1, 0, 1.0, &easy}), minus_infinity);
  EXPECT_EQ(policy.log_score(LoopView{1, 5, 1.0, &noiseless}), minus_infinity);
  EXPECT_EQ(policy.select(0, 0, std::vector<LoopView>{{1, 4, 1.0, &noiseless}, {2, 1, 0.1, &easy}}),
            2);
  EXPECT_EQ(policy.select(0, 0, std::vector<LoopView>{{1, 3, 0.5, &easy}, {2, 3, 0.5, &easy}}), 1);
  EXPECT_EQ(policy.select(0, 0, std::vector<LoopView>{}), no_loop);
  EXPECT_TRUE(policy.needs_error_models());
  EXPECT_FALSE(MaxWeightPolicy(RankingMetric::age).needs_error_models());
  EXPECT_THROW((void)policy.log_score(LoopView{1, 3, 1.0, nullptr}), std::invalid_argument);
}

}  // namespace
}  // namespace ncsmac::mac
