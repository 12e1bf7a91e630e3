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

// A binary heap of buckets: each bucket holds, in insertion order, a run of consecutively
// pushed events of one (time, kind). A push of the same (time, kind) as the last one appends
// to its bucket in O(1) (the common case of N timers for one slot start); any other push
// opens a bucket. Buckets of one (time, kind) hold disjoint, increasing ranges of sequence
// numbers, so ordering buckets by (time, kind, first sequence) and popping each front to back
// gives exactly the order by (time, kind, sequence).
class EventQueue {
 public:
  void push(TimeNs time, EventKind kind, std::uint32_t target, std::uint64_t tag = 0) {
    const Event event{time, next_sequence_++, tag, target, kind};
    ++size_;
    if (open_ != kNone) {
      Bucket& bucket = buckets_[open_];
      if (bucket.time == time && bucket.kind == kind) {
        bucket.events.push_back(event);
        return;
      }
    }
    open_bucket(event);
  }
  bool empty() const { return size_ == 0; }
  // top().time and top().kind, from the heap's key (no bucket lookup).
  TimeNs top_time() const { return heap_.top().time; }
  EventKind top_kind() const { return heap_.top().kind(); }
  const Event& top() const {
    const Bucket& bucket = buckets_[heap_.top().bucket];
    return bucket.events[bucket.head];
  }
  Event pop() {
    const std::uint32_t index = heap_.top().bucket;
    Bucket& bucket = buckets_[index];
    const Event e = bucket.events[bucket.head++];
    --size_;
    if (bucket.head == bucket.events.size()) {
      heap_.pop();
      free_.push_back(index);
      if (open_ == index) open_ = kNone;
    }
    return e;
  }
  std::size_t size() const { return size_; }

 private:
  static constexpr std::uint32_t kNone = 0xFFFF'FFFF;
  // Out of line: a push that cannot append to the open bucket starts a new one.
  void open_bucket(const Event& event);
  struct Bucket {
    TimeNs time = 0;
    EventKind kind = EventKind::transmission_end;
    std::size_t head = 0;  // events before it were popped
    std::vector<Event> events;
  };
  // A bucket's place in the order: its time, then kind and first sequence packed into one
  // word (kind in the top 8 bits; sequences stay below 2^56, billions of years of events), so
  // that the heap compares two integers instead of three fields.
  struct Key {
    TimeNs time;
    std::uint64_t kind_and_sequence;
    std::uint32_t bucket;
    EventKind kind() const { return static_cast<EventKind>(kind_and_sequence >> 56); }
  };
  static std::uint64_t pack(EventKind kind, std::uint64_t sequence) {
    return (static_cast<std::uint64_t>(kind) << 56) | sequence;
  }
  struct Later {
    bool operator()(const Key& a, const Key& b) const {
      return a.time != b.time ? a.time > b.time : a.kind_and_sequence > b.kind_and_sequence;
    }
  };
  std::priority_queue<Key, std::vector<Key>, Later> heap_;
  std::vector<Bucket> buckets_;
  std::vector<std::uint32_t> free_;
  std::uint32_t open_ = kNone;  // the bucket of the last push, while it holds events
  std::size_t size_ = 0;
  std::uint64_t next_sequence_ = 0;
};

}  // namespace ncsmac::sim
