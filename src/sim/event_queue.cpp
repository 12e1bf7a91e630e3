#include "ncsmac/sim/event_queue.hpp"

namespace ncsmac::sim {

void EventQueue::open_bucket(const Event& event) {
  std::uint32_t index;
  if (!free_.empty()) {
    index = free_.back();
    free_.pop_back();
  } else {
    index = static_cast<std::uint32_t>(buckets_.size());
    buckets_.emplace_back();
  }
  Bucket& bucket = buckets_[index];
  bucket.time = event.time;
  bucket.kind = event.kind;
  bucket.head = 0;
  bucket.events.clear();
  bucket.events.push_back(event);
  heap_.push(Key{event.time, pack(event.kind, event.sequence), index});
  open_ = index;
}

}  // namespace ncsmac::sim
