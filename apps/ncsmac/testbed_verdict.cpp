#include "testbed_verdict.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace ncsmac::cli {
namespace {

// More than this share of a role's timers past the tolerance makes the run degraded: its p99
// lateness is then past the tolerance.
constexpr double kDegradedShare = 0.01;
constexpr std::string_view kLatenessSuffix = ".timer_lateness";

}  // namespace

DurationNs timing_tolerance(const testbed::TestbedSetup& setup) {
  return std::min({setup.sample_period, setup.protocol.slot_duration, setup.protocol.poll_timeout}) /
         10;
}

RealTimeAssessment assess_real_time(const TestbedTiming& timing, std::int64_t tolerance_ns,
                                    std::int64_t period_ns) {
  RealTimeAssessment out;
  out.tolerance_ns = tolerance_ns;
  out.period_ns = period_ns;
  for (const auto& [name, samples] : timing.timings) {
    if (!name.ends_with(kLatenessSuffix)) continue;
    RoleLateness role;
    role.role = name.substr(0, name.size() - kLatenessSuffix.size());
    role.timers = samples.size();
    for (const std::int64_t ns : samples.samples()) {
      role.past_tolerance += ns > tolerance_ns ? 1 : 0;
      role.past_period += ns > period_ns ? 1 : 0;
    }
    RealTimeVerdict verdict = RealTimeVerdict::kept;
    if (role.past_period > 0) {
      verdict = RealTimeVerdict::overloaded;
    } else if (static_cast<double>(role.past_tolerance) >
               kDegradedShare * static_cast<double>(role.timers)) {
      verdict = RealTimeVerdict::degraded;
    }
    out.verdict = std::max(out.verdict, verdict);
    out.roles.push_back(std::move(role));
  }
  return out;
}

std::string RealTimeAssessment::text() const {
  const double tolerance_ms = static_cast<double>(tolerance_ns) * 1e-6;
  const double period_ms = static_cast<double>(period_ns) * 1e-6;
  if (verdict == RealTimeVerdict::kept) {
    return fmt::format(
        "real time kept: in every role at most 1 % of the timers were more than {:.2f} ms late "
        "(a tenth of the scenario's shortest period), none a sampling period ({:.1f} ms)",
        tolerance_ms, period_ms);
  }
  // The role that is worst: most timers a period late, then the largest share past the
  // tolerance.
  const auto worst = std::max_element(roles.begin(), roles.end(), [](const auto& a, const auto& b) {
    const double sa = static_cast<double>(a.past_tolerance) / static_cast<double>(std::max<std::uint64_t>(a.timers, 1));
    const double sb = static_cast<double>(b.past_tolerance) / static_cast<double>(std::max<std::uint64_t>(b.timers, 1));
    return a.past_period != b.past_period ? a.past_period < b.past_period : sa < sb;
  });
  const double share = 100.0 * static_cast<double>(worst->past_tolerance) /
                       static_cast<double>(std::max<std::uint64_t>(worst->timers, 1));
  if (verdict == RealTimeVerdict::overloaded) {
    return fmt::format(
        "overload: {} of {} {} timers fired more than a sampling period ({:.1f} ms) late and "
        "{:.1f} % more than {:.2f} ms; this run did not keep real time (see the timing report)",
        worst->past_period, worst->timers, worst->role, period_ms, share, tolerance_ms);
  }
  return fmt::format(
      "real time degraded: {:.1f} % of the {} timers fired more than {:.2f} ms late (a tenth "
      "of the scenario's shortest period; allowed: 1 %), none a sampling period late; timing "
      "noise this large moves the results away from the simulator's",
      share, worst->role, tolerance_ms);
}

}  // namespace ncsmac::cli
