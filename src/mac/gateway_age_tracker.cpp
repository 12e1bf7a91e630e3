#include "ncsmac/mac/gateway_age_tracker.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace ncsmac::mac {

GatewayAgeTracker::GatewayAgeTracker(std::size_t loop_count, DurationNs sample_period)
    : GatewayAgeTracker(std::vector<DurationNs>(std::min<std::size_t>(loop_count, max_loop_id + 1),
                                                sample_period)) {
  if (sample_period <= 0) {
    throw std::invalid_argument("GatewayAgeTracker: the sample period must be > 0 ns");
  }
}

GatewayAgeTracker::GatewayAgeTracker(const std::vector<DurationNs>& sample_periods)
    : entries_(sample_periods.size()) {
  if (sample_periods.size() > max_loop_id) {
    throw std::invalid_argument("GatewayAgeTracker: at most " + std::to_string(max_loop_id) +
                                " loops, got " + std::to_string(sample_periods.size()));
  }
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    if (sample_periods[i] <= 0) {
      throw std::invalid_argument("GatewayAgeTracker: loop " + std::to_string(i + 1) +
                                  ": the sample period must be > 0 ns");
    }
    entries_[i].sample_period = sample_periods[i];
  }
}

void GatewayAgeTracker::throw_out_of_range(LoopId loop) const {
  throw std::out_of_range("GatewayAgeTracker: loop " + std::to_string(loop) + " is not in 1.." +
                          std::to_string(entries_.size()));
}

}  // namespace ncsmac::mac
