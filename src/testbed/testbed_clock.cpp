#include "ncsmac/testbed/testbed_clock.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace ncsmac::testbed {

TestbedClock::TestbedClock(std::int64_t epoch_steady_ns, double time_scale)
    : epoch_ns_(epoch_steady_ns), scale_(time_scale) {
  if (!std::isfinite(time_scale) || time_scale < 1.0) {
    throw std::invalid_argument(
        "time scale " + std::to_string(time_scale) +
        ": allowed is a number >= 1 (scenario time runs that many times faster)");
  }
}

std::int64_t TestbedClock::steady_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

TimeNs TestbedClock::to_scenario(SteadyTime steady) const {
  const std::int64_t real =
      std::chrono::duration_cast<std::chrono::nanoseconds>(steady.time_since_epoch()).count() -
      epoch_ns_;
  if (scale_ == 1.0) return real;
  return static_cast<TimeNs>(std::floor(static_cast<double>(real) * scale_));
}

TestbedClock::SteadyTime TestbedClock::to_steady(TimeNs scenario) const {
  return SteadyTime(std::chrono::nanoseconds(epoch_ns_ + real_ns(scenario)));
}

std::int64_t TestbedClock::real_ns(DurationNs scenario) const {
  if (scale_ == 1.0) return scenario;
  return static_cast<std::int64_t>(std::ceil(static_cast<double>(scenario) / scale_));
}

}  // namespace ncsmac::testbed
