// How well a testbed repetition kept real time (docs/testbed.md, "Real-time verdict"), finer
// than "a timer one sampling period late". From every role's timer lateness: the timers later
// than the scenario's timing tolerance, a tenth of its shortest period (T_s, the slot, the
// poll timeout: 1 ms in the paper's lab), and those later than a sampling period.
//   kept        in every role at most 1 % of the timers were past the tolerance (its p99
//               lateness is within it), none a sampling period late;
//   degraded    in some role more than 1 % were past the tolerance: the protocol's timing was
//               off by more than a tenth of its period often enough to move the numbers away
//               from the simulator's, though no instant was missed outright;
//   overloaded  a timer fired more than a sampling period late: a sampling instant, slot or
//               poll was missed.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ncsmac/core/time.hpp"
#include "ncsmac/testbed/testbed_setup.hpp"
#include "testbed_run_result.hpp"

namespace ncsmac::cli {

enum class RealTimeVerdict { kept = 0, degraded = 1, overloaded = 2 };

struct RoleLateness {
  std::string role;
  std::uint64_t timers = 0;
  std::uint64_t past_tolerance = 0;
  std::uint64_t past_period = 0;
};

struct RealTimeAssessment {
  RealTimeVerdict verdict = RealTimeVerdict::kept;
  std::int64_t tolerance_ns = 0;  // real time
  std::int64_t period_ns = 0;     // one sampling period, real time
  std::vector<RoleLateness> roles;
  // One line: the verdict and, unless kept, the role that set it and by how much.
  std::string text() const;
};

// A tenth of the shortest of T_s, the slot and the poll timeout, in scenario ns.
DurationNs timing_tolerance(const testbed::TestbedSetup& setup);

// From the merged "ROLE.timer_lateness" samples of `timing`; thresholds in real-time ns.
RealTimeAssessment assess_real_time(const TestbedTiming& timing, std::int64_t tolerance_ns,
                                    std::int64_t period_ns);

}  // namespace ncsmac::cli
