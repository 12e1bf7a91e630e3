#include "ncsmac/mac/gateway_age_tracker.hpp"

#include <stdexcept>
#include <string>

namespace ncsmac::mac {

GatewayAgeTracker::GatewayAgeTracker(std::size_t loop_count, DurationNs sample_period)
    : sample_period_(sample_period), entries_(loop_count) {
  if (sample_period <= 0) {
    throw std::invalid_argument("GatewayAgeTracker: the sample period must be > 0 ns");
  }
  if (loop_count > max_loop_id) {
    throw std::invalid_argument("GatewayAgeTracker: at most " + std::to_string(max_loop_id) +
                                " loops, got " + std::to_string(loop_count));
  }
}

void GatewayAgeTracker::throw_out_of_range(LoopId loop) const {
  throw std::out_of_range("GatewayAgeTracker: loop " + std::to_string(loop) + " is not in 1.." +
                          std::to_string(entries_.size()));
}

}  // namespace ncsmac::mac
