// The GW's estimate of each loop's channel reliability (paper eq. channelrel, after WiFresh):
//   r_i(t) = (RX_i^D(t) + 1) / (TX_i^P(t) + 1),
// with RX^D the data frames received from loop i and TX^P the polls sent to it in the last
// `window` (paper: 0.5 s). An event at time e counts at `now` while now − e < window, i.e. it
// leaves the window at e + window. With no events r = 1; r may exceed 1 briefly when a poll has
// left the window and its answer has not.
//
// Events and queries must come with non-decreasing `now` (std::logic_error otherwise): each
// loop keeps its events, polls and data together in the order they came (so in time order), in
// a ring buffer pruned from the oldest, with the two counts beside it; O(1) amortised, no
// allocation once the buffer has grown to the most events a window has held.
#pragma once

#include <cstddef>
#include <limits>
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
  void on_poll_sent(TimeNs now, LoopId loop) { add(now, loop, poll_event); }
  void on_data_received(TimeNs now, LoopId loop) { add(now, loop, data_event); }

  // r_i at `now`, in (0, ∞); 1 when the window holds no event.
  double reliability(LoopId loop, TimeNs now) const {
    const Counts c = counts(loop, now);
    return static_cast<double>(c.data + 1) / static_cast<double>(c.polls + 1);
  }
  // RX^D and TX^P in the window ending at `now` (reliability() is (data + 1) / (polls + 1)).
  struct Counts {
    std::size_t data = 0;
    std::size_t polls = 0;
  };
  Counts counts(LoopId loop, TimeNs now) const {
    const Events& events = advance(loop, now);
    return {events.count[data_event], events.count[poll_event]};
  }
  // When the next event of `loop` leaves the window (counts() decrease then, and not before,
  // unless an event is added); the largest TimeNs when none is held.
  TimeNs next_expiry(LoopId loop) const { return expiry(loop_events(loop)); }
  // counts(loop, now) and then next_expiry(loop), in one call (the polling GW's ranking).
  struct Window {
    Counts counts;
    TimeNs next_expiry = std::numeric_limits<TimeNs>::max();
  };
  Window window(LoopId loop, TimeNs now) const {
    const Events& events = advance(loop, now);
    return {{events.count[data_event], events.count[poll_event]}, expiry(events)};
  }
  // TX^P and RX^D in the window ending at `now`.
  std::size_t polls_in_window(LoopId loop, TimeNs now) const { return counts(loop, now).polls; }
  std::size_t data_in_window(LoopId loop, TimeNs now) const { return counts(loop, now).data; }

  std::size_t loop_count() const { return loop_count_; }
  DurationNs window() const { return window_; }

 private:
  static constexpr std::size_t poll_event = 0;  // index into Events::count
  static constexpr std::size_t data_event = 1;
  struct Event {
    TimeNs time;
    std::size_t kind;  // poll_event or data_event
  };
  struct Events {
    std::vector<Event> ring;        // its size is 0 or a power of two
    std::size_t mask = 0;           // ring.size() − 1 once it has grown
    std::size_t head = 0;           // the oldest event held, when size > 0
    std::size_t size = 0;           // events held
    std::size_t count[2] = {0, 0};  // events held by kind: TX^P, RX^D
  };

  // Checks the loop (std::out_of_range).
  Events& loop_events(LoopId loop) const {
    if (loop == no_loop || loop > loop_count_) throw_unknown_loop(loop);
    return loops_[static_cast<std::size_t>(loop) - 1];
  }
  // Checks the loop and the order of `now`, drops events that left the window at `now`.
  Events& advance(LoopId loop, TimeNs now) const {
    Events& events = loop_events(loop);
    if (now < latest_now_) throw_time_went_back(now);
    latest_now_ = now;
    while (events.size != 0) {
      const Event& oldest = events.ring[events.head];
      if (now - oldest.time < window_) break;
      --events.count[oldest.kind];
      events.head = (events.head + 1) & events.mask;
      --events.size;
    }
    return events;
  }
  // When the oldest event held leaves the window; the largest TimeNs when none is held.
  TimeNs expiry(const Events& events) const {
    if (events.size == 0) return std::numeric_limits<TimeNs>::max();
    const TimeNs first = events.ring[events.head].time;
    return first == std::numeric_limits<TimeNs>::max() ? first : first + window_;
  }
  void add(TimeNs now, LoopId loop, std::size_t kind) {
    Events& events = advance(loop, now);
    if (events.size == events.ring.size()) grow(events);
    events.ring[(events.head + events.size) & events.mask] = Event{now, kind};
    ++events.size;
    ++events.count[kind];
  }
  // Doubles the ring (at least 8 entries), the events held first in order.
  static void grow(Events& events);
  [[noreturn]] void throw_unknown_loop(LoopId loop) const;
  [[noreturn]] void throw_time_went_back(TimeNs now) const;

  DurationNs window_;
  std::size_t loop_count_;  // loops_.size(), kept: size() per query costs pMEF 3 instr./loop-step
  // Mutable: a query prunes expired events, which does not change any answer.
  mutable std::vector<Events> loops_;  // index loop − 1
  mutable TimeNs latest_now_ = 0;
};

}  // namespace ncsmac::mac
