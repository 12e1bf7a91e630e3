// The testbed's real-time verdict (apps/ncsmac/testbed_verdict.hpp) on timer lateness made up
// to fall just inside and just outside each threshold.
#include "testbed_verdict.hpp"

#include <gtest/gtest.h>

namespace ncsmac::cli {
namespace {

constexpr std::int64_t kTolerance = 1'000'000;  // 1 ms
constexpr std::int64_t kPeriod = 10'000'000;    // 10 ms

// `count` radio timers, of which `late` are `late_ns` late and the rest 10 µs.
TestbedTiming radio_timers(int count, int late, std::int64_t late_ns) {
  TestbedTiming timing;
  testbed::TimingSamples& samples = timing.timings["radio.timer_lateness"];
  for (int k = 0; k < count; ++k) samples.add(k < late ? late_ns : 10'000);
  timing.timings["plant.timer_lateness"].add(20'000);
  timing.timings["controller.sample_to_controller"].add(50 * kPeriod);  // not a timer
  return timing;
}

TEST(TestbedVerdict, OnePercentPastTheToleranceIsStillKept) {
  const RealTimeAssessment a = assess_real_time(radio_timers(1000, 10, 2 * kTolerance), kTolerance, kPeriod);
  EXPECT_EQ(a.verdict, RealTimeVerdict::kept);
  ASSERT_EQ(a.roles.size(), 2u);  // plant and radio; the delay is no timer
  EXPECT_EQ(a.roles[1].role, "radio");
  EXPECT_EQ(a.roles[1].past_tolerance, 10u);
  EXPECT_NE(a.text().find("real time kept"), std::string::npos);
}

TEST(TestbedVerdict, MoreThanOnePercentPastTheToleranceIsDegraded) {
  const RealTimeAssessment a = assess_real_time(radio_timers(1000, 11, 2 * kTolerance), kTolerance, kPeriod);
  EXPECT_EQ(a.verdict, RealTimeVerdict::degraded);
  EXPECT_NE(a.text().find("1.1 % of the radio timers"), std::string::npos) << a.text();
}

TEST(TestbedVerdict, ExactlyTheToleranceIsNotPastIt) {
  const RealTimeAssessment a = assess_real_time(radio_timers(100, 50, kTolerance), kTolerance, kPeriod);
  EXPECT_EQ(a.verdict, RealTimeVerdict::kept);
}

TEST(TestbedVerdict, OneTimerASamplingPeriodLateIsOverload) {
  const RealTimeAssessment a = assess_real_time(radio_timers(1000, 1, kPeriod + 1), kTolerance, kPeriod);
  EXPECT_EQ(a.verdict, RealTimeVerdict::overloaded);
  EXPECT_NE(a.text().find("overload: 1 of 1000 radio timers"), std::string::npos) << a.text();
}

TEST(TestbedVerdict, ToleranceIsATenthOfTheShortestPeriod) {
  testbed::TestbedSetup setup;
  setup.sample_period = 10 * kMillisecond;
  setup.protocol.slot_duration = 4 * kMillisecond;
  setup.protocol.poll_timeout = 12 * kMillisecond;
  EXPECT_EQ(timing_tolerance(setup), 400 * kMicrosecond);
  setup.protocol.slot_duration = 20 * kMillisecond;
  EXPECT_EQ(timing_tolerance(setup), kMillisecond);
}

}  // namespace
}  // namespace ncsmac::cli
