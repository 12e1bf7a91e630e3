// The simulator's agenda: events ordered by time, then by kind (what happens first within one
// nanosecond, see EventKind), then by insertion order. The order is total, so a run is
// reproducible bit for bit.
#pragma once

#include <cstdint>
#include <queue>
#include <vector>

#include "ncsmac/core/time.hpp"

namespace ncsmac::sim {

// Within one instant: frames that end are received first, then plants sample and controllers
// act, then MAC timers fire (a slot start sees the sample of the same instant), then radios
// start transmitting what the MACs asked for.
enum class EventKind : std::uint8_t {
  transmission_end = 0,
  sampling_instant = 1,
  mac_timer = 2,
  transmission_start = 3,
};

// Fields ordered for size (32 bytes, not 40: the heap moves events on every push and pop).
struct Event {
  TimeNs time = 0;
  std::uint64_t sequence = 0;  // insertion order, the final tie-break
  std::uint64_t tag = 0;       // kind-specific (a timer's generation, a transmission id)
  std::uint32_t target = 0;    // loop index, radio, or pending transmission, by kind
  EventKind kind = EventKind::transmission_end;
};
static_assert(sizeof(Event) == 32);

class EventQueue {
 public:
  void push(TimeNs time, EventKind kind, std::uint32_t target, std::uint64_t tag = 0) {
    heap_.push(Event{time, next_sequence_++, tag, target, kind});
  }
  bool empty() const { return heap_.empty(); }
  const Event& top() const { return heap_.top(); }
  Event pop() {
    Event e = heap_.top();
    heap_.pop();
    return e;
  }
  std::size_t size() const { return heap_.size(); }

 private:
  struct Later {
    bool operator()(const Event& a, const Event& b) const {
      if (a.time != b.time) return a.time > b.time;
      if (a.kind != b.kind) return a.kind > b.kind;
      return a.sequence > b.sequence;
    }
  };
  std::priority_queue<Event, std::vector<Event>, Later> heap_;
  std::uint64_t next_sequence_ = 0;
};

}  // namespace ncsmac::sim
