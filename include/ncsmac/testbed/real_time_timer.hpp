// A one-shot timer at a scenario time (TestbedClock), on an Asio steady_timer: arming it again
// replaces the armed time. When it fires it records its lateness (steady-clock ns after the
// wanted time) and calls the handler with the wanted time: the instant the handler acts for,
// as a radio whose transmissions are timed acts for a slot start however late its host woke
// (the lateness shows where a frame reaches the air after its start, air_process.hpp).
//
// With a spin margin (set_spin_margin, once per process, 0 by default) the Asio timer wakes
// the process that much real time early and the timer busy-waits on the steady clock for the
// rest, so the kernel's wakeup latency (a few tens of µs when idle) falls inside the margin;
// the cost is up to the margin in CPU time per timer.
//
// Only timers for instants before the run's end (set_measured_until, once per process; no
// bound by default) record their lateness: past the end the plants and controllers stop and
// write their reports while the MAC processes run on until they are stopped, and those
// timers measure the shutdown, not the run.
#pragma once

#include <asio/io_context.hpp>
#include <asio/steady_timer.hpp>
#include <cstdint>
#include <functional>
#include <optional>

#include "ncsmac/core/time.hpp"
#include "ncsmac/testbed/testbed_clock.hpp"
#include "ncsmac/testbed/timing_samples.hpp"

namespace ncsmac::testbed {

class RealTimeTimer {
 public:
  using Handler = std::function<void(TimeNs wanted)>;

  RealTimeTimer(asio::io_context& io, const TestbedClock& clock, TimingSamples& lateness,
                Handler handler);

  // Fires at scenario time `at` (at once when it passed); replaces an armed time.
  void arm(TimeNs at);
  void cancel();
  // A MAC machine's next_wakeup(): armed at it, or cancelled for none.
  void follow(std::optional<TimeNs> wakeup) {
    if (wakeup) {
      arm(*wakeup);
    } else {
      cancel();
    }
  }
  std::optional<TimeNs> armed() const { return armed_; }

  // Every timer of this process wakes `real_ns` (steady-clock ns, ≥ 0) early and spins.
  static void set_spin_margin(std::int64_t real_ns);
  // Timers of this process armed for `end` or later fire without recording their lateness.
  static void set_measured_until(TimeNs end);

 private:
  asio::steady_timer timer_;
  const TestbedClock& clock_;
  TimingSamples& lateness_;
  Handler handler_;
  std::optional<TimeNs> armed_;
  std::uint64_t generation_ = 0;
};

}  // namespace ncsmac::testbed
