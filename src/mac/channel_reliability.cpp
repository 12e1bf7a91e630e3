#include "ncsmac/mac/channel_reliability.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

namespace ncsmac::mac {

namespace {

void drop_expired(std::deque<TimeNs>& events, TimeNs now, DurationNs window) {
  while (!events.empty() && now - events.front() >= window) events.pop_front();
}

}  // namespace

ChannelReliability::ChannelReliability(std::size_t loop_count, DurationNs window)
    : window_(window), loops_(loop_count) {
  if (window <= 0) throw std::invalid_argument("ChannelReliability: the window must be > 0 ns");
}

ChannelReliability::Events& ChannelReliability::advance(LoopId loop, TimeNs now) const {
  if (loop == no_loop || loop > loops_.size()) {
    throw std::out_of_range("ChannelReliability: loop " + std::to_string(loop) + " is not in 1.." +
                            std::to_string(loops_.size()));
  }
  if (now < latest_now_) {
    throw std::logic_error("ChannelReliability: time went back from " +
                           std::to_string(latest_now_) + " ns to " + std::to_string(now) + " ns");
  }
  latest_now_ = now;
  Events& events = loops_[static_cast<std::size_t>(loop) - 1];
  drop_expired(events.polls, now, window_);
  drop_expired(events.data, now, window_);
  return events;
}

void ChannelReliability::on_poll_sent(TimeNs now, LoopId loop) {
  advance(loop, now).polls.push_back(now);
}

void ChannelReliability::on_data_received(TimeNs now, LoopId loop) {
  advance(loop, now).data.push_back(now);
}

TimeNs ChannelReliability::next_expiry(LoopId loop) const {
  if (loop == no_loop || loop > loops_.size()) {
    throw std::out_of_range("ChannelReliability: loop " + std::to_string(loop) + " is not in 1.." +
                            std::to_string(loops_.size()));
  }
  const Events& events = loops_[static_cast<std::size_t>(loop) - 1];
  TimeNs first = std::numeric_limits<TimeNs>::max();
  if (!events.polls.empty()) first = std::min(first, events.polls.front());
  if (!events.data.empty()) first = std::min(first, events.data.front());
  return first == std::numeric_limits<TimeNs>::max() ? first : first + window_;
}

double ChannelReliability::reliability(LoopId loop, TimeNs now) const {
  const Events& events = advance(loop, now);
  return static_cast<double>(events.data.size() + 1) / static_cast<double>(events.polls.size() + 1);
}

std::size_t ChannelReliability::polls_in_window(LoopId loop, TimeNs now) const {
  return advance(loop, now).polls.size();
}

std::size_t ChannelReliability::data_in_window(LoopId loop, TimeNs now) const {
  return advance(loop, now).data.size();
}

}  // namespace ncsmac::mac
