// The per-frame schedules: round robin (eq. roundrobin) and MEF's greedy rule.
#include "ncsmac/mac/frame_schedule.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "ncsmac/mac/ranked_policy.hpp"
#include "ncsmac/mac/round_robin_policy.hpp"

namespace ncsmac::mac {
namespace {

// greedy_schedule of the ranking family's policy with these parameters.
Schedule greedy_schedule(const std::vector<LoopView>& start, std::uint16_t frame_length_slots,
                         RankingPolicy ranking) {
  RankedPolicy policy("ranked", ranking);
  return mac::greedy_schedule(start, frame_length_slots, policy);
}

ErrorModel scalar_model(double a) {
  return ErrorModel(Matrix::Constant(1, 1, a), Matrix::Constant(1, 1, 1.0));
}

// eq. roundrobin: i*[t] = argmin_i {(t + N − i) mod N} on the paper's slots t = 1, 2, ...,
// i.e. the loop with (t − i) mod N = 0. Our slot s is the paper's t = s + 1.
LoopId paper_round_robin(std::uint64_t t, std::size_t n) {
  LoopId best = 0;
  std::uint64_t best_value = n;
  for (std::size_t i = 1; i <= n; ++i) {
    const std::uint64_t value = (t + n - i) % n;
    if (value < best_value) {
      best_value = value;
      best = static_cast<LoopId>(i);
    }
  }
  return best;
}

TEST(FrameSchedule, RoundRobinFollowsThePapersRuleAcrossFrames) {
  for (const std::size_t n : {3u, 15u, 25u}) {
    for (std::uint64_t frame = 0; frame < 10; ++frame) {
      const std::uint64_t first_slot = frame * 20;
      const Schedule schedule = round_robin_schedule(first_slot, 20, n);
      ASSERT_EQ(schedule.size(), 20u);
      for (std::uint64_t k = 0; k < 20; ++k) {
        EXPECT_EQ(schedule[k], paper_round_robin(first_slot + k + 1, n))
            << "N = " << n << ", slot " << first_slot + k;
      }
    }
  }
  EXPECT_EQ(round_robin_schedule(20, 20, 3),
            (Schedule{3, 1, 2, 3, 1, 2, 3, 1, 2, 3, 1, 2, 3, 1, 2, 3, 1, 2, 3, 1}));
  EXPECT_EQ(round_robin_loop(0, 25), 1);
  EXPECT_EQ(round_robin_loop(24, 25), 25);
  EXPECT_EQ(round_robin_loop(25, 25), 1);
  EXPECT_THROW((void)round_robin_loop(0, 0), std::invalid_argument);
}

// Three loops, all Δ̃ = 1 at the frame start; nMSE(Δ) of A = 1.0, 1.1, 1.2 (Σ = 1):
//   Δ     1    2      3        4
//   easy  1    2      3        4
//   mid   1    2.21   3.6741   5.4457
//   hard  1    2.44   4.5136   7.4996
// slot  ages before (easy, mid, hard)   nMSE                 chosen
//   0   1 1 1                           1 1 1                1 (tie)
//   1   1 2 2                           1 2.21 2.44          3
//   2   2 3 1                           2 3.67 1             2
//   3   3 1 2                           3 1 2.44             1
//   4   1 2 3                           1 2.21 4.51          3
//   5   2 3 1                           2 3.67 1             2
// Age alone, with the same ties: 1 2 3 1 2 3.
TEST(FrameSchedule, GreedyMefAsComputedByHand) {
  const ErrorModel easy = scalar_model(1.0);
  const ErrorModel mid = scalar_model(1.1);
  const ErrorModel hard = scalar_model(1.2);
  const std::vector<LoopView> start{{1, 1, 1.0, &easy}, {2, 1, 1.0, &mid}, {3, 1, 1.0, &hard}};
  EXPECT_EQ(greedy_schedule(start, 6, mef()), (Schedule{1, 3, 2, 1, 3, 2}));
  EXPECT_EQ(greedy_schedule(start, 6, mef(RankingMetric::age)),
            (Schedule{1, 2, 3, 1, 2, 3}));
}

// Starting ages matter: easy at Δ̃ = 5 (nMSE 5) beats hard at Δ̃ = 3 (4.51) once, then
// hard (Δ̃ 4: 7.50) and mid (Δ̃ 5: nMSE 1 + 1.21 + 1.4641 + 1.7716 + 2.1436 = 7.5892 > 7.50).
//   slot 0: ages 5 5 3 → mid 7.59, easy 5, hard 4.51  → 2
//   slot 1: ages 6 1 4 → easy 6, hard 7.50            → 3
//   slot 2: ages 7 2 1 → easy 7, mid 2.21             → 1
TEST(FrameSchedule, GreedyMefFromUnequalAges) {
  const ErrorModel easy = scalar_model(1.0);
  const ErrorModel mid = scalar_model(1.1);
  const ErrorModel hard = scalar_model(1.2);
  const std::vector<LoopView> start{{1, 5, 1.0, &easy}, {2, 5, 1.0, &mid}, {3, 3, 1.0, &hard}};
  EXPECT_EQ(greedy_schedule(start, 3, mef()), (Schedule{2, 3, 1}));
}

TEST(FrameSchedule, GreedyKeepsReliabilitiesForTheWholeFrame) {
  // A channel-aware policy on beacons: loop 1's r = 1/4 makes it wait until 0.25·Δ̃1 > Δ̃2.
  const std::vector<LoopView> start{{1, 8, 0.25, nullptr}, {2, 1, 1.0, nullptr}};
  // slot 0: 2 vs 1 → 1; then 0.25·Δ̃1 = 0.25, 0.5, 0.75 against Δ̃2 = 2, 1, 1 → 2, 2, 2.
  EXPECT_EQ(greedy_schedule(start, 4, wifresh()), (Schedule{1, 2, 2, 2}));
}

// Round robin as a policy, asked slot by slot, gives round_robin_schedule for any frame: slot s
// of the frame starting at first_slot goes to loop (s mod N) + 1, whatever the views.
TEST(FrameSchedule, GreedyWithRoundRobinPolicyIsTheRoundRobinSchedule) {
  RoundRobinPolicy policy;
  for (const std::size_t n : {1u, 3u, 15u, 25u}) {
    std::vector<LoopView> views;
    for (std::size_t i = 1; i <= n; ++i) {
      views.push_back({static_cast<LoopId>(i), static_cast<Step>(7 * i % 5), 1.0, nullptr});
    }
    for (const std::uint64_t first_slot :
         {std::uint64_t{0}, std::uint64_t{20}, std::uint64_t{37}, std::uint64_t{1'000'003}}) {
      EXPECT_EQ(mac::greedy_schedule(views, 20, policy, 0, first_slot),
                round_robin_schedule(first_slot, 20, n))
          << "N = " << n << ", first slot " << first_slot;
    }
  }
}

}  // namespace
}  // namespace ncsmac::mac
