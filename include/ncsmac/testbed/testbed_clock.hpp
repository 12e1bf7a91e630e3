// Scenario time in a testbed process: ns since the epoch the orchestrator hands every process
// (a std::chrono::steady_clock reading; on Linux CLOCK_MONOTONIC, shared by every process of
// the machine), run `time_scale` times faster than the steady clock. With time_scale = 1 the
// testbed runs in real time; with S > 1 every duration of the scenario (T_s, slot, airtime,
// poll timeout, processing delay, turnaround) lasts 1/S of its value on the steady clock,
// while the MAC machines, plants and KPIs see the scenario's own times, unchanged.
#pragma once

#include <chrono>
#include <cstdint>

#include "ncsmac/core/time.hpp"

namespace ncsmac::testbed {

class TestbedClock {
 public:
  using SteadyTime = std::chrono::steady_clock::time_point;

  // std::invalid_argument unless time_scale is finite and ≥ 1.
  TestbedClock(std::int64_t epoch_steady_ns, double time_scale);

  // The steady clock now, in ns since its own origin (what an epoch is given in).
  static std::int64_t steady_now_ns();

  TimeNs now() const { return to_scenario(std::chrono::steady_clock::now()); }
  TimeNs to_scenario(SteadyTime steady) const;
  SteadyTime to_steady(TimeNs scenario) const;
  // A scenario duration on the steady clock, in ns (for lateness and delays).
  std::int64_t real_ns(DurationNs scenario) const;

  std::int64_t epoch_steady_ns() const { return epoch_ns_; }
  double time_scale() const { return scale_; }

 private:
  std::int64_t epoch_ns_;
  double scale_;
};

}  // namespace ncsmac::testbed
