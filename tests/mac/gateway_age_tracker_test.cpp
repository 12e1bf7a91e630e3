// GatewayAgeTracker: Δ̃ = 1 + floor((now − t_freshest) / T_s), T_s = 10 ms.
//
//   time (ms)   0        10       20   23        30        40   43  45        53
//   loop 1      start                  rx ν=1              rx ν=0 (older: ignored)
//                                                                 rx ν=3    rx ν=3 (repeat)
//   Δ̃ loop 1    1        2        3    1         1         2    2   1         1 … 2 at 55
//   Δ̃ loop 2    1        2        3    3         4         5    5   5         6
#include "ncsmac/mac/gateway_age_tracker.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace ncsmac::mac {
namespace {

constexpr DurationNs ms = kMillisecond;

TEST(GatewayAgeTracker, CountsSamplingPeriodsSinceTheFreshestReception) {
  GatewayAgeTracker ages(2, 10 * ms);
  EXPECT_EQ(ages.estimated_age(1, 0), 1);
  EXPECT_EQ(ages.estimated_age(1, 10 * ms - 1), 1);
  EXPECT_EQ(ages.estimated_age(1, 10 * ms), 2);
  EXPECT_EQ(ages.estimated_age(1, 20 * ms), 3);
  EXPECT_EQ(ages.freshest_generation_step(1), std::nullopt);

  EXPECT_TRUE(ages.on_data(23 * ms, 1, 1));
  EXPECT_EQ(ages.estimated_age(1, 23 * ms), 1);
  EXPECT_EQ(ages.estimated_age(1, 30 * ms), 1);
  EXPECT_EQ(ages.estimated_age(1, 33 * ms - 1), 1);
  EXPECT_EQ(ages.estimated_age(1, 33 * ms), 2);
  EXPECT_EQ(ages.estimated_age(2, 30 * ms), 4);

  EXPECT_FALSE(ages.on_data(43 * ms, 1, 0));  // older than ν = 1
  EXPECT_EQ(ages.estimated_age(1, 43 * ms), 3);
  EXPECT_TRUE(ages.on_data(45 * ms, 1, 3));
  EXPECT_FALSE(ages.on_data(53 * ms, 1, 3));  // the same update again restarts nothing
  EXPECT_EQ(ages.freshest_arrival(1), 45 * ms);
  EXPECT_EQ(ages.freshest_generation_step(1), 3);
  EXPECT_EQ(ages.estimated_age(1, 54 * ms), 1);
  EXPECT_EQ(ages.estimated_age(1, 55 * ms), 2);
  EXPECT_EQ(ages.estimated_age(2, 53 * ms), 6);
  EXPECT_EQ(ages.freshest_arrival(2), 0);
}

TEST(GatewayAgeTracker, AcceptsANegativeFirstGenerationStep) {
  GatewayAgeTracker ages(1, 10 * ms);
  EXPECT_TRUE(ages.on_data(2 * ms, 1, -1));  // sampled before the start, by a phase offset
  EXPECT_EQ(ages.freshest_generation_step(1), -1);
  EXPECT_EQ(ages.estimated_age(1, 12 * ms), 2);
}

TEST(GatewayAgeTracker, RejectsUnknownLoopsAndBadPeriods) {
  GatewayAgeTracker ages(3, 10 * ms);
  EXPECT_THROW((void)ages.estimated_age(0, 0), std::out_of_range);
  EXPECT_THROW((void)ages.estimated_age(4, 0), std::out_of_range);
  EXPECT_THROW(ages.on_data(0, 4, 1), std::out_of_range);
  EXPECT_THROW(GatewayAgeTracker(3, 0), std::invalid_argument);
}

// Two loops with their own periods, T_1 = 10 ms and T_2 = 20 ms: each Δ̃ counts its own.
//
//   time (ms)   0     10    19    20    30    35    40    55    59    60
//   loop 1      start                   rx ν=2
//   loop 2                  rx ν=0
//   Δ̃ loop 1    1     2     2     3     1     1     2     3     3     4
//   Δ̃ loop 2    1     1     1     1     1     1     2     2     3     3
TEST(GatewayAgeTracker, CountsEachLoopInItsOwnPeriod) {
  GatewayAgeTracker ages(std::vector<DurationNs>{10 * ms, 20 * ms});
  EXPECT_EQ(ages.sample_period(1), 10 * ms);
  EXPECT_EQ(ages.sample_period(2), 20 * ms);
  EXPECT_EQ(ages.estimated_age(1, 10 * ms), 2);
  EXPECT_EQ(ages.estimated_age(2, 10 * ms), 1);
  EXPECT_EQ(ages.estimated_age(2, 20 * ms - 1), 1);
  EXPECT_TRUE(ages.on_data(19 * ms, 2, 0));
  EXPECT_EQ(ages.estimated_age(1, 20 * ms), 3);
  EXPECT_EQ(ages.estimated_age(2, 20 * ms), 1);
  EXPECT_TRUE(ages.on_data(30 * ms, 1, 2));
  EXPECT_EQ(ages.estimated_age(1, 35 * ms), 1);
  EXPECT_EQ(ages.estimated_age(2, 35 * ms), 1);
  EXPECT_EQ(ages.estimated_age(1, 40 * ms), 2);
  EXPECT_EQ(ages.estimated_age(2, 39 * ms - 1), 1);
  EXPECT_EQ(ages.estimated_age(2, 39 * ms), 2);
  EXPECT_EQ(ages.estimated_age(1, 55 * ms), 3);
  EXPECT_EQ(ages.estimated_age(2, 55 * ms), 2);
  EXPECT_EQ(ages.estimated_age(2, 59 * ms), 3);
  EXPECT_EQ(ages.estimated_age(1, 60 * ms), 4);
  EXPECT_EQ(ages.estimated_age(2, 60 * ms), 3);
}

TEST(GatewayAgeTracker, RejectsANonPositivePeriodOfOneLoop) {
  EXPECT_THROW(GatewayAgeTracker(std::vector<DurationNs>{10 * ms, 0}), std::invalid_argument);
  EXPECT_THROW(GatewayAgeTracker(std::vector<DurationNs>{-1, 10 * ms}), std::invalid_argument);
  EXPECT_THROW((void)GatewayAgeTracker(std::vector<DurationNs>{10 * ms}).sample_period(2),
               std::out_of_range);
}

}  // namespace
}  // namespace ncsmac::mac
