#include "ncsmac/mac/channel_reliability.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

namespace ncsmac::mac {

ChannelReliability::ChannelReliability(std::size_t loop_count, DurationNs window)
    : window_(window), loop_count_(loop_count), loops_(loop_count) {
  if (window <= 0) throw std::invalid_argument("ChannelReliability: the window must be > 0 ns");
}

void ChannelReliability::grow(Events& events) {
  const std::size_t capacity = std::max<std::size_t>(8, 2 * events.ring.size());
  std::vector<Event> ring(capacity);
  for (std::size_t k = 0; k < events.size; ++k) {
    ring[k] = events.ring[(events.head + k) & events.mask];
  }
  events.ring = std::move(ring);
  events.mask = capacity - 1;
  events.head = 0;
}

void ChannelReliability::throw_unknown_loop(LoopId loop) const {
  throw std::out_of_range("ChannelReliability: loop " + std::to_string(loop) + " is not in 1.." +
                          std::to_string(loop_count_));
}

void ChannelReliability::throw_time_went_back(TimeNs now) const {
  throw std::logic_error("ChannelReliability: time went back from " + std::to_string(latest_now_) +
                         " ns to " + std::to_string(now) + " ns");
}

}  // namespace ncsmac::mac
