// The timer of a MAC block: one thread that sleeps until the wanted time, then calls `fire`
// (GNU Radio has no timer API; message_strobe and other MAC blocks run a thread of their own).
// It shares one mutex with the block's message handlers, so a machine is never entered by two
// threads at once: `next_wakeup` and `fire` are called with the mutex held, and the thread
// waits on a condition variable with the mutex released. A handler that may have moved the
// wakeup calls notify() (after or while holding the mutex); the thread then re-reads it.
//
// Times are scenario ns on a testbed::TestbedClock (the steady clock since an epoch, scaled).
#pragma once

#include <condition_variable>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>

#include "ncsmac/core/time.hpp"
#include "ncsmac/testbed/testbed_clock.hpp"

namespace ncsmac::radio {

class WakeupThread {
 public:
  // When the thread wants to run next, in scenario ns (nullopt: until notified).
  using NextWakeup = std::function<std::optional<TimeNs>()>;
  // Called once now ≥ the wanted time, with (now, wanted); must move next_wakeup past now or
  // to nullopt (the MAC time contract guarantees that of handle_timer).
  using Fire = std::function<void(TimeNs now, TimeNs wanted)>;

  WakeupThread(std::mutex& mutex, const testbed::TestbedClock& clock, NextWakeup next_wakeup,
               Fire fire);
  ~WakeupThread();  // stops and joins
  WakeupThread(const WakeupThread&) = delete;
  WakeupThread& operator=(const WakeupThread&) = delete;

  // start() once; stop() joins the thread and may be called more than once. Neither may be
  // called with the mutex held.
  void start();
  void stop();
  void notify() { wake_.notify_one(); }

 private:
  void run();

  std::mutex& mutex_;
  const testbed::TestbedClock& clock_;
  NextWakeup next_wakeup_;
  Fire fire_;
  std::condition_variable wake_;
  bool stopping_ = false;  // guarded by mutex_
  std::thread thread_;
};

}  // namespace ncsmac::radio
