#include "ncsmac/testbed/real_time_timer.hpp"

#include <gtest/gtest.h>

#include <asio/io_context.hpp>

namespace ncsmac::testbed {
namespace {

// Fires the timer once at 2 ms of scenario time after a fresh epoch; returns the scenario
// time the handler was given and the lateness recorded.
std::pair<TimeNs, std::int64_t> fire_once() {
  asio::io_context io;
  const TestbedClock clock(TestbedClock::steady_now_ns(), 1.0);
  TimingSamples lateness;
  TimeNs fired_at = -1;
  RealTimeTimer timer(io, clock, lateness, [&](TimeNs now) { fired_at = now; });
  timer.arm(2 * kMillisecond);
  io.run();
  EXPECT_EQ(lateness.samples().size(), 1u);
  return {fired_at, lateness.samples().empty() ? -1 : lateness.samples().front()};
}

TEST(RealTimeTimer, FiresNoEarlierThanItsTimeAndRecordsTheLateness) {
  RealTimeTimer::set_spin_margin(0);
  const auto [fired_at, late_ns] = fire_once();
  EXPECT_GE(fired_at, 2 * kMillisecond);
  EXPECT_GE(late_ns, 0);
}

// With a spin margin larger than the whole wait the Asio timer expires at once and the
// busy-wait alone reaches the wanted time: the handler still never runs early. (How late it
// runs depends on the machine's load, so only the lower bound is checked.)
TEST(RealTimeTimer, SpinMarginWakesEarlyButNeverFiresEarly) {
  RealTimeTimer::set_spin_margin(5'000'000);
  const auto [fired_at, late_ns] = fire_once();
  RealTimeTimer::set_spin_margin(0);
  EXPECT_GE(fired_at, 2 * kMillisecond);
  EXPECT_GE(late_ns, 0);
}

TEST(RealTimeTimer, NegativeSpinMarginIsRefused) {
  EXPECT_THROW(RealTimeTimer::set_spin_margin(-1), std::invalid_argument);
}

}  // namespace
}  // namespace ncsmac::testbed
