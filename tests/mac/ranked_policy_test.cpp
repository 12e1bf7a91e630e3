// RankedPolicy: the ranking family as a SchedulingPolicy makes the choice of
// select(loops, ranking) (mac/ranking_policy.hpp) on any views, ties and NaNs included, and
// reports its parameters and needs.
#include "ncsmac/mac/ranked_policy.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

namespace ncsmac::mac {
namespace {

ErrorModel scalar_model(double a, double sigma = 1.0) {
  return ErrorModel(Matrix::Constant(1, 1, a), Matrix::Constant(1, 1, sigma));
}

TEST(RankedPolicy, SelectsAsTheRankingArgmaxOnRandomViews) {
  const ErrorModel easy = scalar_model(1.0);
  const ErrorModel hard = scalar_model(1.2);
  const ErrorModel noiseless = scalar_model(1.1, 0.0);  // f = 0: log f = −infinity
  const ErrorModel* models[] = {&easy, &hard, &noiseless};
  std::mt19937_64 rng(5);
  for (const RankingPolicy ranking : {wifresh(), mef(), mef(RankingMetric::mse),
                                      mef(RankingMetric::age), pmef(), pmef(RankingMetric::mse)}) {
    RankedPolicy policy("ranked", ranking);
    for (int k = 0; k < 2000; ++k) {
      std::vector<LoopView> views;
      const std::size_t n = 1 + rng() % 8;
      for (std::size_t i = 1; i <= n; ++i) {
        // Few distinct ages and reliabilities, so that scores tie often.
        views.push_back({static_cast<LoopId>(i), static_cast<Step>(rng() % 4),
                         (1.0 + static_cast<double>(rng() % 3)) / 3.0, models[rng() % 3]});
      }
      ASSERT_EQ(policy.select(k, static_cast<std::uint64_t>(k), views), select(views, ranking))
          << name(ranking.metric) << (ranking.channel_aware ? " r" : "") << ", draw " << k;
    }
    EXPECT_EQ(policy.select(0, 0, std::vector<LoopView>{}), no_loop);
  }
}

TEST(RankedPolicy, ReportsItsParametersAndNeeds) {
  const RankedPolicy pmef_policy("pmef", pmef());
  EXPECT_EQ(pmef_policy.name(), "pmef");
  EXPECT_EQ(pmef_policy.ranking(), pmef());
  EXPECT_TRUE(pmef_policy.needs_error_models());
  const RankedPolicy wifresh_policy("wifresh", wifresh());
  EXPECT_EQ(wifresh_policy.ranking(), wifresh());
  EXPECT_FALSE(wifresh_policy.needs_error_models());
  EXPECT_TRUE(RankedPolicy("mef", mef(RankingMetric::mse)).needs_error_models());
}

// eq. polmef against eq. mef on the same views: only the channel-aware one trades a lower
// reliability for age.
TEST(RankedPolicy, ChannelAwarenessWeighsTheReliability) {
  const ErrorModel hard = scalar_model(1.2);
  const std::vector<LoopView> views{{1, 3, 0.25, &hard}, {2, 2, 1.0, &hard}};
  RankedPolicy mef_policy("mef", mef());
  RankedPolicy pmef_policy("pmef", pmef());
  EXPECT_EQ(mef_policy.select(0, 0, views), 1);   // nMSE(3) = 4.51 > nMSE(2) = 2.44
  EXPECT_EQ(pmef_policy.select(0, 0, views), 2);  // 0.25 · 4.51 < 1 · 2.44
}

}  // namespace
}  // namespace ncsmac::mac
