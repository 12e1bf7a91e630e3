// ScoredPolicy: select() is the argmax of log_score over the views (ties to the lowest loop id,
// NaN never preferred, an empty span no_loop), and log_metric_at reads the metric at another age.
#include "ncsmac/mac/scored_policy.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace ncsmac::mac {
namespace {

// Scores by the view's reliability field, so a test sets them directly.
class ByReliability final : public ScoredPolicy {
 public:
  explicit ByReliability(RankingMetric metric) : ScoredPolicy(metric) {}
  std::string_view name() const override { return "by_reliability"; }
  double log_score(const LoopView& view) const override { return view.reliability; }
  double metric_at(const LoopView& view, Step age) const { return log_metric_at(view, age); }
};

std::vector<LoopView> with_scores(const std::vector<double>& scores) {
  std::vector<LoopView> views;
  for (std::size_t i = 0; i < scores.size(); ++i) {
    views.push_back(LoopView{static_cast<LoopId>(i + 1), 1, scores[i], nullptr});
  }
  return views;
}

TEST(ScoredPolicy, GrantsTheLargestScoreTiesToTheLowestLoopNeverNaN) {
  ByReliability policy(RankingMetric::age);
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  constexpr double minus_infinity = -std::numeric_limits<double>::infinity();
  EXPECT_EQ(policy.select(0, 0, with_scores({1.0, 3.0, 2.0})), 2);
  EXPECT_EQ(policy.select(0, 0, with_scores({1.0, 3.0, 3.0})), 2);
  EXPECT_EQ(policy.select(0, 0, with_scores({nan, -5.0})), 2);
  EXPECT_EQ(policy.select(0, 0, with_scores({minus_infinity, minus_infinity})), 1);
  EXPECT_EQ(policy.select(0, 0, {}), no_loop);
  EXPECT_EQ(policy.ranking(), std::nullopt);
}

TEST(ScoredPolicy, ReadsTheMetricAtAnotherAgeAndNeedsModelsForErrorMetrics) {
  const ErrorModel hard(Matrix::Constant(1, 1, 1.2), Matrix::Constant(1, 1, 1.0));
  const LoopView view{1, 7, 1.0, &hard};
  EXPECT_EQ(ByReliability(RankingMetric::mse).metric_at(view, 3), hard.log_mse(3));
  EXPECT_EQ(ByReliability(RankingMetric::age).metric_at(view, 3), std::log(3.0));
  EXPECT_FALSE(ByReliability(RankingMetric::age).needs_error_models());
  EXPECT_TRUE(ByReliability(RankingMetric::nmse).needs_error_models());
}

}  // namespace
}  // namespace ncsmac::mac
