#include "wakeup_thread.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

namespace ncsmac::radio {
namespace {

// Real time, so margins: the thread must fire at or after each wanted time (never early), in
// order, and within 200 ms of it (a loaded 2-core CI machine wakes a thread within a few ms;
// 200 ms flags a thread that missed its wakeup and waited for something else).
TEST(WakeupThread, FiresEachWakeupOnceAtOrAfterItsTimeInOrder) {
  std::mutex mutex;
  const testbed::TestbedClock clock(testbed::TestbedClock::steady_now_ns(), 1.0);
  std::vector<TimeNs> wanted_times = {5 * kMillisecond, 15 * kMillisecond, 30 * kMillisecond};
  std::size_t next = 0;
  std::vector<std::pair<TimeNs, TimeNs>> fired;  // (now, wanted)
  WakeupThread thread(
      mutex, clock,
      [&]() -> std::optional<TimeNs> {
        if (next == wanted_times.size()) return std::nullopt;
        return wanted_times[next];
      },
      [&](TimeNs now, TimeNs wanted) {
        fired.emplace_back(now, wanted);
        ++next;
      });
  thread.start();
  std::this_thread::sleep_for(std::chrono::milliseconds(80));
  thread.stop();
  ASSERT_EQ(fired.size(), 3U);
  for (std::size_t i = 0; i < fired.size(); ++i) {
    EXPECT_EQ(fired[i].second, wanted_times[i]);
    EXPECT_GE(fired[i].first, wanted_times[i]);
    EXPECT_LT(fired[i].first - wanted_times[i], 200 * kMillisecond);
  }
}

TEST(WakeupThread, ANotifiedEarlierWakeupIsTakenAndStopJoinsAnIdleThread) {
  std::mutex mutex;
  const testbed::TestbedClock clock(testbed::TestbedClock::steady_now_ns(), 1.0);
  std::optional<TimeNs> wakeup = 10 * kSecond;  // far away: the thread sleeps
  std::optional<TimeNs> fired_at;
  WakeupThread thread(
      mutex, clock, [&] { return wakeup; },
      [&](TimeNs now, TimeNs) {
        fired_at = now;
        wakeup.reset();
      });
  thread.start();
  std::this_thread::sleep_for(std::chrono::milliseconds(10));
  {
    const std::lock_guard lock(mutex);
    wakeup = clock.now();  // as a handler that moved the machine's wakeup to now
  }
  thread.notify();
  const auto t0 = std::chrono::steady_clock::now();
  while (true) {
    {
      const std::lock_guard lock(mutex);
      if (fired_at) break;
    }
    ASSERT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(2)) << "notify ignored";
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  const auto stop_start = std::chrono::steady_clock::now();
  thread.stop();  // idle (no wakeup): stop must not wait for one
  EXPECT_LT(std::chrono::steady_clock::now() - stop_start, std::chrono::seconds(1));
}

}  // namespace
}  // namespace ncsmac::radio
