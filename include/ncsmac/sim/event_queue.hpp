// The simulator's agenda: events ordered by time, then by kind (what happens first within one
// nanosecond, see EventKind), then by insertion order. The order is total, so a run is
// reproducible bit for bit.
#pragma once

#include <cstdint>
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
//
// A bucket is a linked list of nodes in one pool (reused through a free list), and the heap
// holds one key per bucket, naming its front node. Popping a front that has a successor only
// moves the key on to it: the bucket keeps its place, as its remaining events still come
// before every other bucket's. So an event costs no allocation, and most pushes and pops of a
// run touch the heap once.
class EventQueue {
 public:
  [[gnu::always_inline]] void push(TimeNs time, EventKind kind, std::uint32_t target, std::uint64_t tag = 0) {
    const std::uint64_t sequence = next_sequence_++;
    const std::uint32_t node = store(Event{time, sequence, tag, target, kind});
    if (open_tail_ != kNone) {
      Node& tail = nodes_[open_tail_];
      if (tail.event.time == time && tail.event.kind == kind) {
        tail.next = node;
        open_tail_ = node;
        return;
      }
    }
    push_key(Key{bias(time), pack(kind, sequence), node});
    open_tail_ = node;
  }
  // Takes the sequence number the next push would get, for an event pushed later with
  // push_reserved(): it then sits in the order exactly where a push now would have put it.
  // (A runtime that defers an event, such as a timer re-armed later while an earlier one is
  // queued, keeps the order of the eager push without queueing it now.)
  std::uint64_t reserve_sequence() {
    open_tail_ = kNone;  // a later push must not join a bucket across the reserved number
    return next_sequence_++;
  }
  // Pushes an event with a sequence number from reserve_sequence(), in a bucket of its own.
  void push_reserved(TimeNs time, EventKind kind, std::uint32_t target, std::uint64_t tag,
                     std::uint64_t sequence) {
    const std::uint32_t node = store(Event{time, sequence, tag, target, kind});
    push_key(Key{bias(time), pack(kind, sequence), node});
  }
  // Whether an event of (time, kind) with `sequence` (from reserve_sequence()) would be popped
  // before every queued one: a runtime may then handle it without queueing it.
  bool precedes_all(TimeNs time, EventKind kind, std::uint64_t sequence) const {
    if (size_ == 0) return true;
    const Event& front = nodes_[heap_.front().node].event;
    return order(Key{bias(time), pack(kind, sequence), 0}) <
           order(Key{bias(front.time), pack(front.kind, front.sequence), 0});
  }
  bool empty() const { return size_ == 0; }
  // top().time and top().kind, from the heap's key (no node lookup).
  TimeNs top_time() const { return heap_.front().time(); }
  EventKind top_kind() const { return heap_.front().kind(); }
  const Event& top() const { return nodes_[heap_.front().node].event; }
  Event pop() {
    const std::uint32_t node = heap_.front().node;
    Node& front = nodes_[node];
    const Event e = front.event;
    --size_;
    if (front.next != kNone) {
      heap_.front().node = front.next;
    } else {
      if (open_tail_ == node) open_tail_ = kNone;
      pop_key();
    }
    front.next = free_;
    free_ = node;
    return e;
  }
  std::size_t size() const { return size_; }

 private:
  static constexpr std::uint32_t kNone = 0xFFFF'FFFF;
  struct Node {
    Event event;
    std::uint32_t next = kNone;  // the bucket's next event, or in the free list the next free node
  };
  // A bucket's place in the order: its time, then kind and first sequence packed into one
  // word (kind in the top 8 bits; sequences stay below 2^56, billions of years of events).
  // The time is kept with its sign bit flipped, so that (time, kind_and_sequence) compares as
  // one unsigned 128-bit number: a compare and a subtract with borrow, no branch, where two
  // fields compared in turn cost a branch per heap level. Keys are unique (sequences are), so
  // the order, and with it every run, does not depend on how the heap moves them.
  struct Key {
    std::uint64_t biased_time;  // time ^ 2^63: the signed order as an unsigned one
    std::uint64_t kind_and_sequence;
    std::uint32_t node;  // the bucket's front
    TimeNs time() const { return static_cast<TimeNs>(biased_time ^ kTimeBias); }
    EventKind kind() const { return static_cast<EventKind>(kind_and_sequence >> 56); }
  };
  __extension__ using Order = unsigned __int128;
  static constexpr std::uint64_t kTimeBias = std::uint64_t{1} << 63;
  static std::uint64_t bias(TimeNs time) { return static_cast<std::uint64_t>(time) ^ kTimeBias; }
  static std::uint64_t pack(EventKind kind, std::uint64_t sequence) {
    return (static_cast<std::uint64_t>(kind) << 56) | sequence;
  }
  static Order order(const Key& key) {
    return (static_cast<Order>(key.biased_time) << 64) | key.kind_and_sequence;
  }
  static bool later(const Key& a, const Key& b) { return order(a) > order(b); }
  // Puts `event` in a free node, not yet in a bucket, and counts it.
  std::uint32_t store(const Event& event) {
    const std::uint32_t node = allocate();
    nodes_[node] = Node{event, kNone};
    ++size_;
    return node;
  }
  std::uint32_t allocate() {
    if (free_ == kNone) return grow();
    const std::uint32_t node = free_;
    free_ = nodes_[node].next;
    return node;
  }
  // Out of line: the pool and the heap grow only until they hold the most events (buckets)
  // ever queued at once.
  std::uint32_t grow();
  void grow_heap();
  // Inline, with the heap's size kept apart from its vector's: with the few buckets a MAC
  // pass of a polling protocol queues (one or two), the call and the vector's bookkeeping cost
  // more than the sifting.
  void push_key(const Key& key) {
    if (heap_size_ == heap_.size()) grow_heap();
    rise(heap_size_++, key);
  }
  // `key` into the heap at `hole` or above it: the parents later than it move down.
  void rise(std::size_t hole, const Key& key) {
    Key* const heap = heap_.data();
    while (hole > 0) {
      const std::size_t parent = (hole - 1) / 2;
      if (!later(heap[parent], key)) break;
      heap[hole] = heap[parent];
      hole = parent;
    }
    heap[hole] = key;
  }
  void pop_key() {
    if (--heap_size_ > 0) refill_front();
  }
  // After the front left: the last key takes a place in heap_[0, heap_size_).
  void refill_front();

  std::vector<Key> heap_;  // a binary min-heap by (time, kind_and_sequence) in [0, heap_size_)
  std::size_t heap_size_ = 0;
  std::vector<Node> nodes_;
  std::uint32_t free_ = kNone;       // the first free node
  std::uint32_t open_tail_ = kNone;  // the node of the last push, while its bucket is queued
  std::size_t size_ = 0;
  std::uint64_t next_sequence_ = 0;
};

}  // namespace ncsmac::sim
