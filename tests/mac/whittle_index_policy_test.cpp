// WhittleIndexPolicy: the index it ranks by against closed forms computed here independently of
// theory::whittle_index (Kadota et al. 2018's index for f = Δ; the geometric sums of a scalar
// loop's MSE), a beacon frame it fills by hand-computed indices, the capped and raised success
// probability, logarithms past the MSE's overflow, and its needs.
#include "ncsmac/mac/whittle_index_policy.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "ncsmac/mac/frame_schedule.hpp"
#include "ncsmac/mac/policy_registry.hpp"
#include "scored_policy_testing.hpp"

namespace ncsmac::mac {
namespace {

using testing::scalar_model;
using testing::score_of;

// f(h) = h: W(h) = (r h / 2)(h + (2 − r)/r) (Kadota et al. 2018, Whittle index with unit
// weight), from T(h+1) = (h+1)/r + (1−r)/r² and S(h) = h(h+1)/2.
TEST(WhittleIndexPolicy, AgeMetricIsKadotasClosedForm) {
  const WhittleIndexPolicy policy(RankingMetric::age);
  for (const double r : {1.0, 0.8, 0.5, 0.2, 0.05}) {
    for (Step h = 1; h <= 60; ++h) {
      const double hd = static_cast<double>(h);
      const double expected = r * hd / 2.0 * (hd + (2.0 - r) / r);
      // The series is summed to 1e-13 relative; exp(log(·)) adds a few ulps.
      EXPECT_NEAR(score_of(policy, h, r) / expected, 1.0, 1e-11) << "h " << h << ", r " << r;
    }
  }
}

// A scalar loop x' = a x + w, σ = 1: MSE(h) = (q^h − 1)/(q − 1), q = a² (eq. MSEage), so
//   S(h)   = [q (q^h − 1)/(q − 1) − h] / (q − 1),
//   T(h+1) = [q^{h+1} / (1 − (1 − r) q) − 1/r] / (q − 1)      ((1 − r) q < 1),
// and W = r (r h T − S), linear in f: σ = 2 doubles MSE and W, and nMSE = MSE / σ is then the
// σ = 1 MSE again.
TEST(WhittleIndexPolicy, MseOfAScalarLoopIsTheGeometricClosedForm) {
  for (const double a : {1.1, 1.2, 0.9}) {
    const double q = a * a;
    const ErrorModel model = scalar_model(a);
    const ErrorModel doubled_noise = scalar_model(a, 2.0);
    const WhittleIndexPolicy mse(RankingMetric::mse);
    const WhittleIndexPolicy nmse(RankingMetric::nmse);
    for (const double r : {1.0, 0.9, 0.6, 0.35}) {
      ASSERT_LT((1.0 - r) * q, 1.0);
      for (Step h = 1; h <= 40; ++h) {
        const double hd = static_cast<double>(h);
        const double qh = std::pow(q, hd);
        const double s = (q * (qh - 1.0) / (q - 1.0) - hd) / (q - 1.0);
        const double t = (q * qh / (1.0 - (1.0 - r) * q) - 1.0 / r) / (q - 1.0);
        const double expected = r * (r * hd * t - s);
        SCOPED_TRACE(::testing::Message() << "a " << a << ", r " << r << ", h " << h);
        // Closed form and series agree to ~1e-12; the closed form's own cancellation
        // (r h T − S at h = 1, q near 1) costs a few more digits, hence 1e-9.
        EXPECT_NEAR(score_of(mse, h, r, &model) / expected, 1.0, 1e-9);
        EXPECT_NEAR(score_of(mse, h, r, &doubled_noise) / (2.0 * expected), 1.0, 1e-9);
        EXPECT_NEAR(score_of(nmse, h, r, &doubled_noise) / expected, 1.0, 1e-9);
      }
    }
  }
}

// A beacon frame of six slots filled greedily (mac/frame_schedule.hpp: the chosen loop's
// predicted age becomes 1, the others grow by 1), metric AoI, r = (0.5, 1, 1):
//   W(h, 0.5) = h (h + 3) / 4        W(h, 1) = h (h + 1) / 2
//   slot        0         1         2         3         4         5
//   ages Δ̃     5 1 3     1 2 4     2 3 1     3 1 2     1 2 3     2 3 1
//   W           10 1 6    1 3 10    2.5 6 1   4.5 1 3   1 3 6     2.5 6 1
//   grant       1         3         2         1         3         2
// WiFresh (r Δ̃) grants 3 1 2 3 2 1 on the same frame: it leaves loop 1, whose attempts fail
// half the time, for later (2.5 < 3 in slot 0), where the index serves it first because every
// failed attempt costs it a growing age.
TEST(WhittleIndexPolicy, FillsABeaconFrameByHandComputedIndices) {
  const std::vector<LoopView> frame_start{
      {1, 5, 0.5, nullptr}, {2, 1, 1.0, nullptr}, {3, 3, 1.0, nullptr}};
  WhittleIndexPolicy policy(RankingMetric::age);
  EXPECT_EQ(greedy_schedule(frame_start, 6, policy, 0, 0), (Schedule{1, 3, 2, 1, 3, 2}));
  const auto wifresh = make_policy("wifresh");
  EXPECT_EQ(greedy_schedule(frame_start, 6, *wifresh, 0, 0), (Schedule{3, 1, 2, 3, 2, 1}));
}

// The estimate r^ch may exceed 1 (a poll left the window before its answer): p = 1 then.
// Where (1 − r) q ≥ 1 the series diverges and p is raised halfway to 1: A = 1.2 (q = 1.44),
// r = 0.2 gives 0.8 · 1.44 ≥ 1, so p = 0.6 (0.4 · 1.44 < 1), the closed form at r = 0.6.
TEST(WhittleIndexPolicy, CapsTheEstimateAtOneAndRaisesItWhereTheSeriesDiverges) {
  const WhittleIndexPolicy age(RankingMetric::age);
  EXPECT_EQ(score_of(age, 7, 1.5), score_of(age, 7, 1.0));
  const ErrorModel hard = scalar_model(1.2);
  const WhittleIndexPolicy mse(RankingMetric::mse);
  for (const Step h : {1, 4, 30}) {
    EXPECT_EQ(score_of(mse, h, 0.2, &hard), score_of(mse, h, 0.6, &hard)) << h;
    EXPECT_LT(score_of(mse, h, 0.6, &hard), score_of(mse, h, 0.4, &hard)) << h;  // converges
  }
  // Only p = 1 is left for r = 0.01 and q = 1e6 (A = 1000): (1 − p) q < 1 needs p > 1 − 1e-6.
  const ErrorModel wild = scalar_model(1000.0);
  EXPECT_TRUE(std::isfinite(mse.log_score(LoopView{1, 3, 0.01, &wild})));
}

// MSE(Δ) of A = 1.2 overflows a double near Δ ≈ 1950; the logarithm of the index stays finite
// and keeps the older loop first.
TEST(WhittleIndexPolicy, RanksPastTheOverflowOfTheMse) {
  const ErrorModel hard = scalar_model(1.2);
  WhittleIndexPolicy policy(RankingMetric::mse);
  ASSERT_TRUE(std::isinf(hard.mse(2100)));
  const double older = policy.log_score(LoopView{1, 2100, 0.9, &hard});
  const double younger = policy.log_score(LoopView{2, 2099, 0.9, &hard});
  EXPECT_TRUE(std::isfinite(older));
  EXPECT_GT(older, younger);
  const std::vector<LoopView> views{{1, 2099, 0.9, &hard}, {2, 2100, 0.9, &hard}};
  EXPECT_EQ(policy.select(0, 0, views), 2);
}

// Δ̃ = 0 and a noiseless loop have nothing to gain (−infinity); ties go to the lowest id.
TEST(WhittleIndexPolicy, ZeroGainsAndTiesGoToTheLowestLoop) {
  const ErrorModel noiseless = scalar_model(1.1, 0.0);
  const ErrorModel easy = scalar_model(1.0);
  WhittleIndexPolicy policy(RankingMetric::nmse);
  constexpr double minus_infinity = -std::numeric_limits<double>::infinity();
  EXPECT_EQ(policy.log_score(LoopView{1, 0, 1.0, &easy}), minus_infinity);
  EXPECT_EQ(policy.log_score(LoopView{1, 9, 1.0, &noiseless}), minus_infinity);
  EXPECT_EQ(policy.select(0, 0,
                          std::vector<LoopView>{
                              {1, 9, 1.0, &noiseless}, {2, 0, 1.0, &easy}, {3, 1, 0.1, &easy}}),
            3);
  EXPECT_EQ(policy.select(0, 0, std::vector<LoopView>{{1, 0, 1.0, &easy}, {2, 0, 1.0, &easy}}), 1);
  EXPECT_EQ(policy.select(0, 0, std::vector<LoopView>{{1, 2, 0.5, &easy}, {2, 2, 0.5, &easy}}), 1);
  EXPECT_EQ(policy.select(0, 0, std::vector<LoopView>{}), no_loop);
}

TEST(WhittleIndexPolicy, NeedsErrorModelsForTheErrorMetrics) {
  EXPECT_FALSE(WhittleIndexPolicy(RankingMetric::age).needs_error_models());
  EXPECT_EQ(WhittleIndexPolicy(RankingMetric::age).ranking(), std::nullopt);
  for (const RankingMetric metric :
       {RankingMetric::mse, RankingMetric::nmse, RankingMetric::control_cost}) {
    const WhittleIndexPolicy policy(metric);
    EXPECT_TRUE(policy.needs_error_models());
    EXPECT_THROW((void)policy.log_score(LoopView{1, 3, 1.0, nullptr}), std::invalid_argument);
  }
  const ErrorModel without_weight = scalar_model(1.1);
  EXPECT_THROW(
      (void)WhittleIndexPolicy(RankingMetric::control_cost).log_score({1, 3, 1.0, &without_weight}),
      std::logic_error);
}

}  // namespace
}  // namespace ncsmac::mac
