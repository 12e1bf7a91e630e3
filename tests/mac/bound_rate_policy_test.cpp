// BoundRatePolicy: its rates are the lower bound's relaxed delivery rates (computed here per
// loop, without the policy's grouping by class), a beacon frame it fills by hand-checked
// scores x·Δ̃, the bound reached exactly where the rates fit together (identical loops, and a
// loop at rate 1/3 beside four at 1/6), the rates remade when a channel estimate moves, and its
// needs and ties.
#include "ncsmac/mac/bound_rate_policy.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include "ncsmac/mac/frame_schedule.hpp"
#include "ncsmac/theory/scheduling_bound.hpp"
#include "scored_policy_testing.hpp"

namespace ncsmac::mac {
namespace {

using testing::scalar_model;

std::vector<LoopView> views_of(const std::vector<const ErrorModel*>& models,
                               const std::vector<Step>& ages, double reliability = 1.0) {
  std::vector<LoopView> views;
  for (std::size_t i = 0; i < models.size(); ++i) {
    views.push_back(LoopView{static_cast<LoopId>(i + 1), ages[i], reliability, models[i]});
  }
  return views;
}

// The network-mean MSE per slot over `slots` slots after `warmup`, one reliable delivery per
// slot: the granted loop's age is 1 in the next slot, every other loop's grows by one (the
// bound's model, docs/bound.md).
double mean_mse(BoundRatePolicy& policy, std::vector<LoopView> views, int warmup, int slots) {
  double total = 0.0;
  for (int t = 0; t < warmup + slots; ++t) {
    const LoopId chosen = policy.select(0, static_cast<std::uint64_t>(t), views);
    if (t >= warmup) {
      for (const LoopView& v : views) total += v.error_model->mse(v.estimated_age);
    }
    for (LoopView& v : views) v.estimated_age = v.loop == chosen ? 1 : v.estimated_age + 1;
  }
  return total / static_cast<double>(slots) / static_cast<double>(views.size());
}

theory::SchedulingBound bound_per_loop(const std::vector<const ErrorModel*>& models, double q,
                                       Step ages) {
  std::vector<theory::BoundLoop> loops;
  for (const ErrorModel* model : models) {
    theory::BoundLoop loop;
    for (Step age = 1; age <= ages; ++age) loop.metric_by_age.push_back(model->mse(age));
    loop.success_probability = q;
    loops.push_back(loop);
  }
  return theory::scheduling_lower_bound(loops);
}

TEST(BoundRatePolicy, RatesAreTheBoundsRelaxedRates) {
  const ErrorModel easy = scalar_model(1.0);
  const ErrorModel mid = scalar_model(1.1);
  const ErrorModel hard = scalar_model(1.2);
  // The paper's classes in the order easy, mid, hard, twice, then N = 15 of them.
  for (const std::size_t n : {6u, 15u}) {
    std::vector<const ErrorModel*> models;
    for (std::size_t i = 0; i < n; ++i) models.push_back(i % 3 == 0 ? &easy : i % 3 == 1 ? &mid : &hard);
    BoundRatePolicy policy(RankingMetric::mse);
    (void)policy.select(0, 0, views_of(models, std::vector<Step>(n, 1)));
    // The policy's first table is 8N + 64 ages long; these rates' gaps are far shorter, so a
    // table of 2000 ages gives the same rates (the extension beyond a table only matters for
    // loops it leaves unserved).
    const theory::SchedulingBound bound = bound_per_loop(models, 1.0, 2000);
    ASSERT_EQ(policy.delivery_rates().size(), n);
    double attempts = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      EXPECT_NEAR(policy.delivery_rates()[i], bound.delivery_rates[i], 1e-9) << n << " " << i;
      attempts += policy.delivery_rates()[i];
    }
    EXPECT_NEAR(attempts, 1.0, 1e-9);
  }
}

// Loop 1 is a = 1.3, loops 2..5 are a = 1.0: the bound's rates are 1/3 and 1/6 (the loop at
// 1/3 fills a third of the slots, the four at 1/6 the rest). Scores x·Δ̃:
//   slot   ages Δ̃          scores                        grant
//   0      1 2 3 4 5        1/3 1/3 1/2 2/3 5/6           5
//   1      2 3 4 5 1        2/3 1/2 2/3 5/6 1/6           4
//   2      3 4 5 1 2        1   2/3 5/6 1/6 1/3           1
//   3      1 5 6 2 3        1/3 5/6 1   1/3 1/2           3
//   4      2 6 1 3 4        2/3 1   1/6 1/2 2/3           2
//   5      3 1 2 4 5        1   1/6 1/3 2/3 5/6           1
//   6      1 2 3 5 6        1/3 1/3 1/2 5/6 1             5
// and from slot 2 on the frame repeats 1 3 2 1 5 4: loop 1 every 3 slots, each other every 6.
TEST(BoundRatePolicy, FillsABeaconFrameByHandCheckedScores) {
  const ErrorModel fast = scalar_model(1.3);
  const ErrorModel easy = scalar_model(1.0);
  const std::vector<const ErrorModel*> models{&fast, &easy, &easy, &easy, &easy};
  BoundRatePolicy policy(RankingMetric::mse);
  EXPECT_EQ(greedy_schedule(views_of(models, {1, 2, 3, 4, 5}), 14, policy),
            (Schedule{5, 4, 1, 3, 2, 1, 5, 4, 1, 3, 2, 1, 5, 4}));
  EXPECT_NEAR(policy.delivery_rates()[0], 1.0 / 3.0, 1e-12);
  for (std::size_t i = 1; i < 5; ++i) EXPECT_NEAR(policy.delivery_rates()[i], 1.0 / 6.0, 1e-12);
}

// Where a periodic schedule serves every loop at exactly its rate, the policy finds it and
// pays the bound: identical loops (round robin, S(N)/N) and the network of the frame above.
TEST(BoundRatePolicy, ReachesTheBoundWhereTheRatesFitTogether) {
  const ErrorModel hard = scalar_model(1.2);
  for (const std::size_t n : {1u, 2u, 7u, 15u}) {
    const std::vector<const ErrorModel*> models(n, &hard);
    std::vector<Step> ages(n);
    std::iota(ages.begin(), ages.end(), Step{1});
    BoundRatePolicy policy(RankingMetric::mse);
    const double bound = bound_per_loop(models, 1.0, 500).value;
    // Whole periods of N slots after the warm-up: the mean is exact up to rounding.
    EXPECT_NEAR(mean_mse(policy, views_of(models, ages), 30, static_cast<int>(60 * n)) / bound,
                1.0, 1e-12)
        << n;
  }
  const ErrorModel fast = scalar_model(1.3);
  const ErrorModel easy = scalar_model(1.0);
  const std::vector<const ErrorModel*> models{&fast, &easy, &easy, &easy, &easy};
  BoundRatePolicy policy(RankingMetric::mse);
  const double bound = bound_per_loop(models, 1.0, 500).value;
  EXPECT_NEAR(mean_mse(policy, views_of(models, {1, 2, 3, 4, 5}), 2, 600) / bound, 1.0, 1e-12);
}

// On a lossy link a delivery takes 1/q attempts: at q = 0.5 for every loop, N identical loops
// get delivery rate 1/(2N) (the attempts fill the slot). A move of the estimate by more than
// 10 % remakes the rates at the next check (N grants later), a smaller one does not.
TEST(BoundRatePolicy, RatesCountAttemptsAndFollowTheEstimate) {
  const ErrorModel mid = scalar_model(1.1);
  const std::vector<const ErrorModel*> models(4, &mid);
  BoundRatePolicy policy(RankingMetric::mse);
  (void)policy.select(0, 0, views_of(models, {1, 2, 3, 4}, 0.5));
  for (const double rate : policy.delivery_rates()) EXPECT_NEAR(rate, 1.0 / 8.0, 1e-12);
  (void)policy.select(0, 4, views_of(models, {1, 2, 3, 4}, 0.52));  // 4 % off: kept
  for (const double rate : policy.delivery_rates()) EXPECT_NEAR(rate, 1.0 / 8.0, 1e-12);
  (void)policy.select(0, 5, views_of(models, {1, 2, 3, 4}, 1.0));  // before the next check
  for (const double rate : policy.delivery_rates()) EXPECT_NEAR(rate, 1.0 / 8.0, 1e-12);
  (void)policy.select(0, 8, views_of(models, {1, 2, 3, 4}, 1.0));
  for (const double rate : policy.delivery_rates()) EXPECT_NEAR(rate, 1.0 / 4.0, 1e-12);
  // Another loop count remakes them at once.
  (void)policy.select(0, 9, views_of({&mid, &mid}, {1, 2}, 1.0));
  for (const double rate : policy.delivery_rates()) EXPECT_NEAR(rate, 1.0 / 2.0, 1e-12);
}

// A loop whose relaxed rate is 0 is never granted while others score. Beside 40 loops with
// a = 1.5 (MSE(40) ≈ 1e14) the bound's price is about 40·MSE(41), and an easy loop (MSE(Δ) = Δ)
// served every k slots pays (k(k+1)/2 + p)/k, least near k = √(2p) ≈ 1e8: past the longest
// table (2^16 ages), so the relaxation never serves it.
TEST(BoundRatePolicy, ALoopTheRelaxationNeverServesScoresLast) {
  const ErrorModel easy = scalar_model(1.0);
  const ErrorModel hard = scalar_model(1.5);
  std::vector<const ErrorModel*> models(40, &hard);
  models.push_back(&easy);
  BoundRatePolicy policy(RankingMetric::mse);
  std::vector<LoopView> views = views_of(models, std::vector<Step>(41, 1));
  views.back().estimated_age = 100000;
  EXPECT_NE(policy.select(0, 0, views), 41);
  EXPECT_EQ(policy.delivery_rates().back(), 0.0);
  for (std::size_t i = 0; i < 40; ++i) EXPECT_NEAR(policy.delivery_rates()[i], 1.0 / 40.0, 1e-12);
}

TEST(BoundRatePolicy, TiesNeedsAndErrors) {
  const ErrorModel mid = scalar_model(1.1);
  BoundRatePolicy policy(RankingMetric::nmse);
  EXPECT_EQ(policy.select(0, 0, std::vector<LoopView>{}), no_loop);
  // Equal rates and ages: the lowest id.
  EXPECT_EQ(policy.select(0, 0, views_of({&mid, &mid, &mid}, {2, 3, 3})), 2);
  // Age 0 scores −infinity.
  EXPECT_EQ(policy.select(0, 1, views_of({&mid, &mid, &mid}, {0, 0, 1})), 3);
  EXPECT_TRUE(policy.needs_error_models());
  EXPECT_FALSE(BoundRatePolicy(RankingMetric::age).needs_error_models());
  EXPECT_EQ(policy.name(), "bound_rate");
  BoundRatePolicy by_mse(RankingMetric::mse);
  try {
    (void)by_mse.select(0, 0, views_of({nullptr, nullptr}, {1, 2}));
    FAIL() << "no error";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("loop 1 has no error model; the metric mse"),
              std::string::npos)
        << error.what();
  }
  // The AoI metric needs no model: two loops alternate.
  BoundRatePolicy by_age(RankingMetric::age);
  EXPECT_EQ(greedy_schedule(views_of({nullptr, nullptr}, {1, 2}), 4, by_age),
            (Schedule{2, 1, 2, 1}));
  EXPECT_NEAR(by_age.delivery_rates()[0], 0.5, 1e-12);
}

}  // namespace
}  // namespace ncsmac::mac
