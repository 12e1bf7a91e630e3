#include "ncsmac/sim/event_queue.hpp"

#include <algorithm>

namespace ncsmac::sim {

std::uint32_t EventQueue::grow() {
  nodes_.emplace_back();
  return static_cast<std::uint32_t>(nodes_.size() - 1);
}

void EventQueue::grow_heap() { heap_.resize(std::max<std::size_t>(16, 2 * heap_.size())); }

void EventQueue::refill_front() {
  const std::size_t size = heap_size_;
  const Key last = heap_[size];
  // The hole left by the front goes down to a leaf along the earlier children, one comparison
  // per level, and the last key rises from there: it is about as late as any, so it rarely
  // rises far, where sifting it down from the front would compare it at every level too.
  std::size_t hole = 0;
  for (std::size_t child = 1; child < size; child = 2 * hole + 1) {
    if (child + 1 < size && later(heap_[child], heap_[child + 1])) ++child;
    heap_[hole] = heap_[child];
    hole = child;
  }
  rise(hole, last);
}

}  // namespace ncsmac::sim
