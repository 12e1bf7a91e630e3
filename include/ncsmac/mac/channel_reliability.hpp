// The GW's estimate of each loop's channel reliability (paper eq. channelrel, after WiFresh):
//   r_i(t) = (RX_i^D(t) + 1) / (TX_i^P(t) + 1),
// with RX^D the data frames received from loop i and TX^P the polls sent to it in the last
// `window` (paper: 0.5 s). An event at time e counts at `now` while now − e < window, i.e. it
// leaves the window at e + window. With no events r = 1; r may exceed 1 briefly when a poll has
// left the window and its answer has not.
//
// Events and queries must come with non-decreasing `now` (std::logic_error otherwise): each
// loop keeps two deques of event times that are pruned from the front, O(1) amortised.
#pragma once

#include <cstddef>
#include <deque>
#include <vector>

#include "ncsmac/core/time.hpp"
#include "ncsmac/mac/frame.hpp"

namespace ncsmac::mac {

inline constexpr DurationNs default_reliability_window = 500 * kMillisecond;

class ChannelReliability {
 public:
  // Loops 1..loop_count; window > 0 (std::invalid_argument).
  explicit ChannelReliability(std::size_t loop_count,
                              DurationNs window = default_reliability_window);

  // Loops outside 1..loop_count: std::out_of_range.
  void on_poll_sent(TimeNs now, LoopId loop);
  void on_data_received(TimeNs now, LoopId loop);

  // r_i at `now`, in (0, ∞); 1 when the window holds no event.
  double reliability(LoopId loop, TimeNs now) const;
  // RX^D and TX^P in the window ending at `now` (reliability() is (data + 1) / (polls + 1)).
  struct Counts {
    std::size_t data = 0;
    std::size_t polls = 0;
  };
  Counts counts(LoopId loop, TimeNs now) const {
    const Events& events = advance(loop, now);
    return {events.data.size(), events.polls.size()};
  }
  // When the next event of `loop` leaves the window (counts() decrease then, and not before,
  // unless an event is added); the largest TimeNs when none is held.
  TimeNs next_expiry(LoopId loop) const;
  // TX^P and RX^D in the window ending at `now`.
  std::size_t polls_in_window(LoopId loop, TimeNs now) const;
  std::size_t data_in_window(LoopId loop, TimeNs now) const;

  std::size_t loop_count() const { return loops_.size(); }
  DurationNs window() const { return window_; }

 private:
  struct Events {
    std::deque<TimeNs> polls;
    std::deque<TimeNs> data;
  };
  // Checks the loop and the order of `now`, drops events that left the window at `now`.
  Events& advance(LoopId loop, TimeNs now) const;

  DurationNs window_;
  // Mutable: a query prunes expired events, which does not change any answer.
  mutable std::vector<Events> loops_;  // index loop − 1
  mutable TimeNs latest_now_ = 0;
};

}  // namespace ncsmac::mac
