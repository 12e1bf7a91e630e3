#include "ncsmac/testbed/testbed_clock.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace ncsmac::testbed {
namespace {

TEST(TestbedClock, ScenarioTimeRunsTimeScaleTimesFaster) {
  const std::int64_t epoch = 5'000'000'000;
  const TestbedClock clock(epoch, 4.0);
  const TestbedClock::SteadyTime one_second_later(std::chrono::nanoseconds(epoch + kSecond));
  EXPECT_EQ(clock.to_scenario(one_second_later), 4 * kSecond);
  EXPECT_EQ(clock.to_steady(4 * kSecond), one_second_later);
  EXPECT_EQ(clock.real_ns(10 * kMillisecond), 2'500'000);
  EXPECT_EQ(clock.to_scenario(TestbedClock::SteadyTime(std::chrono::nanoseconds(epoch))), 0);
}

TEST(TestbedClock, RealTimeIsTheSteadyClockFromTheEpoch) {
  const TestbedClock clock(TestbedClock::steady_now_ns(), 1.0);
  const TimeNs now = clock.now();
  EXPECT_GE(now, 0);
  EXPECT_LT(now, kSecond);
  EXPECT_EQ(clock.real_ns(123), 123);
}

TEST(TestbedClock, TimeScaleBelowOneOrNotFiniteIsRefused) {
  EXPECT_THROW(TestbedClock(0, 0.5), std::invalid_argument);
  EXPECT_THROW(TestbedClock(0, std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace ncsmac::testbed
