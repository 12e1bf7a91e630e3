// GroupedRankingIndex against the plain scan, select(gateway_loop_views(...)) of
// mac/ranking_policy.hpp, on a tracker and a ChannelReliability fed the same events: every
// decision and every frame schedule the same loop, ties included.
#include "ncsmac/mac/grouped_ranking_index.hpp"

#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

#include "ncsmac/mac/frame_schedule.hpp"
#include "ncsmac/mac/gateway_loop_views.hpp"
#include "ncsmac/mac/ranked_policy.hpp"

namespace ncsmac::mac {
namespace {

constexpr DurationNs ms = kMillisecond;

ErrorModel scalar_model(double a) {
  return ErrorModel(Matrix::Constant(1, 1, a), Matrix::Constant(1, 1, 1.0));
}

// The models the loops share, in turn: equal scores between loops of one model; a = 0.5 whose
// log nMSE stops growing in floating point after a few tens of periods (equal scores at
// different ages); a noiseless loop (log f = −infinity at every age); an unstable and a 2×2
// one.
struct Models {
  ErrorModel easy = scalar_model(1.0);
  ErrorModel hard = scalar_model(1.2);
  ErrorModel stable = scalar_model(0.5);
  ErrorModel noiseless{Matrix::Constant(1, 1, 1.1), Matrix::Zero(1, 1)};
  ErrorModel planar = [] {
    Matrix a(2, 2);
    a << 1.1, 0.2, 0.0, 0.9;
    return ErrorModel(a, Matrix::Identity(2, 2));
  }();
  std::vector<const ErrorModel*> per_loop(std::size_t loops, std::size_t kinds) const {
    const ErrorModel* all[] = {&stable, &easy, &hard, &noiseless, &planar};
    std::vector<const ErrorModel*> models;
    for (std::size_t i = 0; i < loops; ++i) models.push_back(all[i % kinds]);
    return models;
  }
};

struct Case {
  std::size_t loops;
  std::size_t model_kinds;  // how many of Models' models the loops cycle through
  bool mixed_periods;       // loops at 10 ms and 20 ms, else all at 10 ms
  DurationNs window;        // of eq. channelrel
};

// Random polls, answers, deliveries (fresh, repeated, older) and time steps of a quarter
// period (equal ages from different arrivals) up to long quiet spells (saturated log f);
// after each event the index and the scan choose, and every eighth event a frame of 20 slots
// is scheduled both ways.
void run(const Case& c, const RankingPolicy& policy, std::uint64_t seed) {
  SCOPED_TRACE(testing::Message() << "N " << c.loops << " kinds " << c.model_kinds << " mixed "
                                  << c.mixed_periods << " window " << c.window << " "
                                  << name(policy.metric) << (policy.channel_aware ? " r" : ""));
  const Models m;
  const std::vector<const ErrorModel*> models = m.per_loop(c.loops, c.model_kinds);
  std::vector<DurationNs> periods(c.loops, 10 * ms);
  if (c.mixed_periods) {
    for (std::size_t i = 0; i < c.loops; i += 3) periods[i] = 20 * ms;
  }
  GatewayAgeTracker ages(periods);
  ChannelReliability reliability(c.loops, c.window);
  GroupedRankingIndex index(policy, ages, models);
  RankedPolicy ranked("ranked", policy);
  std::mt19937_64 rng(seed);
  std::vector<Step> newest(c.loops, 0);
  TimeNs now = 0;
  std::size_t decisions = 0;
  std::size_t frames = 0;
  for (int k = 0; k < 3000 && !testing::Test::HasFailure(); ++k) {
    const std::uint64_t step = rng() % 16;
    now += step < 14 ? static_cast<TimeNs>(rng() % 9) * (10 * ms / 4)
                     : static_cast<TimeNs>(rng() % 400) * ms;
    const auto loop = static_cast<LoopId>(1 + rng() % c.loops);
    const std::uint64_t action = rng() % 4;
    if (action == 0) {
      reliability.on_poll_sent(now, loop);
      index.reliability_changed(loop);
    } else if (action <= 2) {
      const Step nu = rng() % 5 == 0 ? newest[loop - 1] - 1 : newest[loop - 1] + 1;
      newest[loop - 1] = std::max(newest[loop - 1], nu);
      if (ages.on_data(now, loop, nu)) index.set_arrival(loop, now);
      if (action == 1) {
        reliability.on_data_received(now, loop);
        index.reliability_changed(loop);
      }
    }
    index.refresh_reliability(now, reliability);
    const std::vector<LoopView> views = gateway_loop_views(now, ages, reliability, models);
    const LoopId expected = select(views, policy);
    ASSERT_EQ(index.best(now), expected) << "event " << k << " at " << now;
    ++decisions;
    if (k % 8 == 0) {
      const Schedule plain = greedy_schedule(views, 20, ranked, now, 0, ages, 10 * ms);
      const std::optional<Schedule> grouped = greedy_schedule(index, 20, now, 10 * ms);
      ASSERT_TRUE(grouped.has_value());
      ASSERT_EQ(*grouped, plain) << "frame at event " << k;
      ASSERT_EQ(index.best(now), expected) << "the schedule left the index changed";
      ++frames;
    }
  }
  EXPECT_EQ(decisions, 3000u);
  EXPECT_GT(frames, 300u);
}

TEST(GroupedRankingIndex, EveryChoiceAndScheduleIsTheScans) {
  const RankingPolicy policies[] = {wifresh(), pmef(), pmef(RankingMetric::mse), mef(),
                                    RankingPolicy{RankingMetric::age, false}};
  const Case cases[] = {
      {1, 1, false, 500 * ms},   {7, 5, true, 500 * ms},    {64, 3, false, 500 * ms},
      {64, 5, true, 30 * ms},    {300, 1, false, 500 * ms}, {300, 3, true, 500 * ms},
      {1000, 2, false, 60 * ms},
  };
  std::uint64_t seed = 1;
  for (const Case& c : cases) {
    for (const RankingPolicy& policy : policies) run(c, policy, seed++);
  }
}

// One model of a = 0.5: log nMSE saturates after a few tens of periods, so after a long quiet
// spell many loops at different ages tie, and the lowest id among them must win, not the
// earliest arrival.
TEST(GroupedRankingIndex, ASaturatedPlateauGoesToTheLowestLoop) {
  const ErrorModel stable = scalar_model(0.5);
  const std::vector<const ErrorModel*> models(5, &stable);
  GatewayAgeTracker ages(5, 10 * ms);
  GroupedRankingIndex index(mef(), ages, models);
  // Loop 4 arrived first, then 5, 3, 2 and 1 10 ms apart: loop 4 has the largest age.
  TimeNs at = 0;
  for (const LoopId loop : {4, 5, 3, 2, 1}) {
    at += 10 * ms;
    ages.on_data(at, loop, 1);
    index.set_arrival(loop, at);
  }
  EXPECT_EQ(index.best(60 * ms), 4u);  // ages 5 4 3 2 1 of loops 4 5 3 2 1: no plateau yet
  ASSERT_EQ(stable.log_nmse(200), stable.log_nmse(300));
  EXPECT_EQ(index.best(100 * 300 * ms), 1u);
  EXPECT_EQ(index.group_count(), 1u);
}

// A head older than the tables hold: the index says it cannot tell, and the caller scans.
TEST(GroupedRankingIndex, AnAgeBeyondTheTablesIsLeftToTheScan) {
  GatewayAgeTracker ages(3, 1 * ms);
  GroupedRankingIndex index(wifresh(), ages, {});
  EXPECT_EQ(index.best(10 * ms), 1u);
  EXPECT_EQ(index.best(TimeNs{1} << 40), no_loop);
}

// Loops move between groups as their log r changes, and back when the window empties.
TEST(GroupedRankingIndex, GroupsFollowTheReliability) {
  GatewayAgeTracker ages(4, 10 * ms);
  ChannelReliability reliability(4, 100 * ms);
  GroupedRankingIndex index(wifresh(), ages, {});
  EXPECT_EQ(index.group_count(), 1u);
  reliability.on_poll_sent(0, 1);  // loop 1: r = 1/2
  index.reliability_changed(1);
  index.refresh_reliability(0, reliability);
  EXPECT_EQ(index.group_count(), 2u);
  EXPECT_EQ(index.best(5 * ms), 2u);                 // equal ages: r = 1 beats 1/2
  index.refresh_reliability(100 * ms, reliability);  // the poll left the window
  EXPECT_EQ(index.group_count(), 1u);
  EXPECT_EQ(index.best(100 * ms), 1u);
}

}  // namespace
}  // namespace ncsmac::mac
