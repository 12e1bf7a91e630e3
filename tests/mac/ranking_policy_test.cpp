// RankingPolicy: log scores, argmax with ties to the lowest loop id, and the paper's presets.
#include "ncsmac/mac/ranking_policy.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace ncsmac::mac {
namespace {

ErrorModel scalar_model(double a, double sigma = 1.0) {
  return ErrorModel(Matrix::Constant(1, 1, a), Matrix::Constant(1, 1, sigma));
}

TEST(RankingPolicy, PresetsFollowThePapersEquations) {
  EXPECT_EQ(wifresh(), (RankingPolicy{RankingMetric::age, true}));
  EXPECT_EQ(mef(), (RankingPolicy{RankingMetric::nmse, false}));
  EXPECT_EQ(mef(RankingMetric::mse), (RankingPolicy{RankingMetric::mse, false}));
  EXPECT_EQ(pmef(), (RankingPolicy{RankingMetric::nmse, true}));
  EXPECT_EQ(pmef(RankingMetric::mse), (RankingPolicy{RankingMetric::mse, true}));
  EXPECT_STREQ(name(RankingMetric::nmse), "nmse");
}

TEST(RankingPolicy, LogScoreIsLogOfReliabilityTimesPenalty) {
  const ErrorModel hard = scalar_model(1.2, 2.0);
  const LoopView view{4, 3, 0.5, &hard};
  // MSE(3) = 2 (1 + 1.44 + 1.44²) = 9.0272; nMSE(3) = 4.5136.
  EXPECT_NEAR(wifresh().log_score(view), std::log(0.5 * 3.0), 1e-12);
  EXPECT_NEAR(mef(RankingMetric::age).log_score(view), std::log(3.0), 1e-12);
  EXPECT_NEAR(mef(RankingMetric::mse).log_score(view), std::log(9.0272), 1e-12);
  EXPECT_NEAR(mef().log_score(view), std::log(4.5136), 1e-12);
  EXPECT_NEAR(pmef().log_score(view), std::log(0.5 * 4.5136), 1e-12);
  EXPECT_EQ(wifresh().log_score(LoopView{1, 0, 1.0, nullptr}),
            -std::numeric_limits<double>::infinity());
}

TEST(RankingPolicy, ControlCostRanksByTheExpectedExtraLqgCost) {
  // C(Δ) = m·MSE(Δ) for a scalar loop with weight m: hard (A = 1.2, Σ = 2, m = 5) at Δ̃ = 3 has
  // C = 5 · 9.0272 = 45.136; mid (A = 1.1, Σ = 1, m = 50) at Δ̃ = 2 has 50 · 2.21 = 110.5.
  const ErrorModel hard(Matrix::Constant(1, 1, 1.2), Matrix::Constant(1, 1, 2.0),
                        Matrix::Constant(1, 1, 5.0));
  const ErrorModel mid(Matrix::Constant(1, 1, 1.1), Matrix::Constant(1, 1, 1.0),
                       Matrix::Constant(1, 1, 50.0));
  const LoopView hard_view{1, 3, 0.5, &hard};
  const LoopView mid_view{2, 2, 0.2, &mid};
  EXPECT_STREQ(name(RankingMetric::control_cost), "control_cost");
  EXPECT_NEAR(mef(RankingMetric::control_cost).log_score(hard_view), std::log(45.136), 1e-12);
  EXPECT_NEAR(pmef(RankingMetric::control_cost).log_score(mid_view), std::log(0.2 * 110.5), 1e-12);
  // Unaware: mid's 110.5 wins; aware: hard's 0.5 · 45.136 = 22.568 beats mid's 22.1. By nMSE
  // hard wins either way (4.5136 against 2.21), so the metric changes the choice.
  const std::vector<LoopView> views = {hard_view, mid_view};
  EXPECT_EQ(select(views, mef(RankingMetric::control_cost)), 2);
  EXPECT_EQ(select(views, pmef(RankingMetric::control_cost)), 1);
  EXPECT_EQ(select(views, mef()), 1);
  EXPECT_EQ(log_error_metric(RankingMetric::control_cost, hard, 3), hard.log_control_cost(3));
  // A model made without M cannot rank by control cost.
  const ErrorModel without = scalar_model(1.2);
  EXPECT_THROW(mef(RankingMetric::control_cost).log_score(LoopView{1, 3, 1.0, &without}),
               std::logic_error);
  EXPECT_THROW(mef(RankingMetric::control_cost).log_score(LoopView{1, 3, 1.0, nullptr}),
               std::invalid_argument);
}

TEST(RankingPolicy, LogScoreIsTheSumOfItsTerms) {
  const ErrorModel model = scalar_model(1.2, 0.5);
  for (const RankingPolicy policy : {wifresh(), mef(), pmef(), mef(RankingMetric::mse),
                                     pmef(RankingMetric::mse)}) {
    for (const Step age : {0, 1, 7, 40}) {
      for (const double reliability : {0.25, 1.0, 1.5}) {
        const LoopView view{3, age, reliability, &model};
        const double log_f = policy.log_metric(view);
        const double log_r = policy.log_reliability_term(view);
        EXPECT_EQ(log_r, policy.channel_aware ? std::log(reliability) : 0.0);
        EXPECT_EQ(policy.log_score(view), policy.channel_aware ? log_r + log_f : log_f);
      }
    }
  }
}

TEST(RankingPolicy, ArgmaxNeverPrefersNanAndBreaksTiesByLowestLoop) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double minus_infinity = -std::numeric_limits<double>::infinity();
  LoopArgmax argmax;
  argmax.offer(4, nan);  // the first candidate is taken, as −infinity
  EXPECT_EQ(argmax.best, 4);
  EXPECT_EQ(argmax.best_score, minus_infinity);
  argmax.offer(2, minus_infinity);  // a tie: the lower id wins
  EXPECT_EQ(argmax.best, 2);
  argmax.offer(5, 1.0);
  argmax.offer(3, nan);
  argmax.offer(6, 1.0);
  argmax.offer(1, 1.0);
  EXPECT_EQ(argmax.best, 1);
  EXPECT_EQ(argmax.best_score, 1.0);
}

TEST(RankingPolicy, MseMetricsNeedAnErrorModel) {
  const LoopView view{1, 3, 1.0, nullptr};
  EXPECT_THROW((void)mef().log_score(view), std::invalid_argument);
  EXPECT_THROW((void)pmef(RankingMetric::mse).log_score(view), std::invalid_argument);
  EXPECT_NO_THROW((void)wifresh().log_score(view));
}

TEST(RankingPolicy, SelectTakesTheArgmax) {
  const std::vector<LoopView> loops{
      {1, 4, 1.0, nullptr}, {2, 7, 1.0, nullptr}, {3, 5, 1.0, nullptr}};
  EXPECT_EQ(select(loops, wifresh()), 2);
  // r·Δ̃: 1·4, 0.5·7 = 3.5, 1·5: loop 3.
  const std::vector<LoopView> unreliable{
      {1, 4, 1.0, nullptr}, {2, 7, 0.5, nullptr}, {3, 5, 1.0, nullptr}};
  EXPECT_EQ(select(unreliable, wifresh()), 3);
  EXPECT_EQ(select(unreliable, mef(RankingMetric::age)), 2);  // channel-unaware
}

TEST(RankingPolicy, TiesGoToTheLowestLoopIdInAnyOrder) {
  const std::vector<LoopView> loops{
      {5, 3, 1.0, nullptr}, {2, 3, 1.0, nullptr}, {7, 3, 1.0, nullptr}, {4, 1, 1.0, nullptr}};
  EXPECT_EQ(select(loops, wifresh()), 2);
  // r·Δ̃ = 0.5·4 = 2 = 1·2: equal scores, loop 3 before loop 6.
  const std::vector<LoopView> equal{{6, 2, 1.0, nullptr}, {3, 4, 0.5, nullptr}};
  EXPECT_EQ(select(equal, wifresh()), 3);
  const std::vector<LoopView> all_zero{{9, 0, 1.0, nullptr}, {8, 0, 1.0, nullptr}};
  EXPECT_EQ(select(all_zero, wifresh()), 8);
  EXPECT_EQ(select(std::vector<LoopView>{}, wifresh()), no_loop);
}

TEST(RankingPolicy, OverflowingMsesKeepTheirOrder) {
  const ErrorModel hard = scalar_model(1.2);
  const ErrorModel mid = scalar_model(1.1);
  ASSERT_TRUE(std::isinf(hard.mse(5000)));
  ASSERT_TRUE(std::isinf(mid.mse(5000)));  // plain values cannot tell them apart
  const std::vector<LoopView> loops{{1, 5000, 1.0, &mid}, {2, 5000, 1.0, &hard}};
  EXPECT_EQ(select(loops, mef(RankingMetric::mse)), 2);
  EXPECT_EQ(select(loops, pmef()), 2);
  const std::vector<LoopView> swapped{{1, 5000, 1.0, &hard}, {2, 5000, 1.0, &mid}};
  EXPECT_EQ(select(swapped, mef(RankingMetric::mse)), 1);
  // Even a 1e-100 reliability does not pull the hard loop below the mid one: their log MSEs
  // differ by about 5000·2·ln(1.2/1.1) ≈ 870 ≫ ln(1e100) ≈ 230.
  const std::vector<LoopView> weighted{{1, 5000, 1.0, &mid}, {2, 5000, 1e-100, &hard}};
  EXPECT_EQ(select(weighted, pmef(RankingMetric::mse)), 2);
}

TEST(RankingPolicy, NormalisedMsePrefersTheHardLoopAtEqualAges) {
  const ErrorModel easy = scalar_model(1.0, 1.0);
  const ErrorModel hard = scalar_model(1.2, 1.0);
  const std::vector<LoopView> loops{{1, 3, 1.0, &easy}, {2, 3, 1.0, &hard}};
  EXPECT_EQ(select(loops, pmef()), 2);
  EXPECT_EQ(select(loops, wifresh()), 1);  // age alone: a tie, to loop 1
  // Raw MSE vs nMSE: a loop with tiny Σ (like the pendulum) loses under raw MSE only.
  const ErrorModel tiny = scalar_model(1.2, 1e-6);
  const std::vector<LoopView> mixed{{1, 3, 1.0, &easy}, {2, 3, 1.0, &tiny}};
  EXPECT_EQ(select(mixed, mef(RankingMetric::mse)), 1);
  EXPECT_EQ(select(mixed, mef(RankingMetric::nmse)), 2);
}

}  // namespace
}  // namespace ncsmac::mac
