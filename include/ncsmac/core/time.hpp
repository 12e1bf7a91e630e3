// Wall-clock time of an experiment, shared by every runtime (simulator, testbed, GNU Radio):
// an integer count of nanoseconds since the experiment's start. Integers keep event order
// exact and runs reproducible; 2^63 ns is 292 years.
#pragma once

#include <cstdint>

namespace ncsmac {

using TimeNs = std::int64_t;      // an instant, ns since the experiment's start
using DurationNs = std::int64_t;  // a span of time in ns

inline constexpr DurationNs kNanosecond = 1;
inline constexpr DurationNs kMicrosecond = 1'000;
inline constexpr DurationNs kMillisecond = 1'000'000;
inline constexpr DurationNs kSecond = 1'000'000'000;

constexpr double to_seconds(DurationNs d) { return static_cast<double>(d) * 1e-9; }
constexpr double to_milliseconds(DurationNs d) { return static_cast<double>(d) * 1e-6; }

}  // namespace ncsmac
