#include "ncsmac/testbed/real_time_timer.hpp"

#include <gtest/gtest.h>

#include <asio/io_context.hpp>
#include <limits>

namespace ncsmac::testbed {
namespace {

struct Fired {
  TimeNs wanted = -1;    // the time the handler was given
  TimeNs fired_at = -1;  // the clock when it ran
  std::int64_t late_ns = -1;
};

// Fires the timer once at 2 ms of scenario time after a fresh epoch; `samples` how many
// lateness samples that is expected to record.
Fired fire_once(std::size_t samples = 1) {
  asio::io_context io;
  const TestbedClock clock(TestbedClock::steady_now_ns(), 1.0);
  TimingSamples lateness;
  Fired fired;
  RealTimeTimer timer(io, clock, lateness, [&](TimeNs wanted) {
    fired.wanted = wanted;
    fired.fired_at = clock.now();
  });
  timer.arm(2 * kMillisecond);
  io.run();
  EXPECT_EQ(lateness.samples().size(), samples);
  if (!lateness.samples().empty()) fired.late_ns = lateness.samples().front();
  return fired;
}

// The handler is told the time it was armed for, however late it runs.
TEST(RealTimeTimer, FiresNoEarlierThanItsTimeAndRecordsTheLateness) {
  RealTimeTimer::set_spin_margin(0);
  const Fired fired = fire_once();
  EXPECT_EQ(fired.wanted, 2 * kMillisecond);
  EXPECT_GE(fired.fired_at, 2 * kMillisecond);
  EXPECT_GE(fired.late_ns, 0);
}

// With a spin margin larger than the whole wait the Asio timer expires at once and the
// busy-wait alone reaches the wanted time: the handler still never runs early. (How late it
// runs depends on the machine's load, so only the lower bound is checked.)
TEST(RealTimeTimer, SpinMarginWakesEarlyButNeverFiresEarly) {
  RealTimeTimer::set_spin_margin(5'000'000);
  const Fired fired = fire_once();
  RealTimeTimer::set_spin_margin(0);
  EXPECT_EQ(fired.wanted, 2 * kMillisecond);
  EXPECT_GE(fired.fired_at, 2 * kMillisecond);
  EXPECT_GE(fired.late_ns, 0);
}

// A timer for the run's end or later still fires on time but is not measured; one before it is.
TEST(RealTimeTimer, TimersFromTheRunsEndOnFireUnmeasured) {
  RealTimeTimer::set_measured_until(2 * kMillisecond);
  const Fired at_end = fire_once(0);
  RealTimeTimer::set_measured_until(2 * kMillisecond + 1);
  const Fired before_end = fire_once(1);
  RealTimeTimer::set_measured_until(std::numeric_limits<TimeNs>::max());
  EXPECT_EQ(at_end.wanted, 2 * kMillisecond);
  EXPECT_GE(at_end.fired_at, 2 * kMillisecond);
  EXPECT_EQ(at_end.late_ns, -1);
  EXPECT_GE(before_end.late_ns, 0);
}

TEST(RealTimeTimer, NegativeSpinMarginIsRefused) {
  EXPECT_THROW(RealTimeTimer::set_spin_margin(-1), std::invalid_argument);
}

}  // namespace
}  // namespace ncsmac::testbed
