// A node's transmit buffer of status updates (paper section "Network": LCFS with a single
// update by default, since an older update never helps the controller once a newer one
// exists; FCFS as an option, for comparisons).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "ncsmac/mac/frame.hpp"

namespace ncsmac::mac {

enum class QueueDiscipline {
  lcfs,  // one update; a new sample replaces an unsent one
  fcfs,  // a queue served oldest first; when full, the oldest is dropped
};

class UpdateBuffer {
 public:
  explicit UpdateBuffer(QueueDiscipline discipline = QueueDiscipline::lcfs,
                        std::size_t fcfs_capacity = 64);

  // Stores `update`; returns how many stored updates it pushed out unsent (0 or 1: LCFS
  // replaced one, FCFS dropped the oldest of a full queue), for the node's
  // MacStats::updates_dropped. Inline: a node calls it for every sample, and LCFS writes the
  // one update in place.
  std::size_t push(const Data& update) {
    if (discipline_ != QueueDiscipline::lcfs) return push_fcfs(update);
    lcfs_update_ = update;
    const std::size_t replaced = lcfs_held_ ? 1 : 0;
    lcfs_held_ = true;
    return replaced;
  }
  bool empty() const { return size() == 0; }
  std::size_t size() const {
    return discipline_ == QueueDiscipline::lcfs ? (lcfs_held_ ? 1 : 0) : fcfs_count_;
  }
  // The update to send next (LCFS: the only one; FCFS: the oldest). Requires !empty().
  const Data& front() const {
    return discipline_ == QueueDiscipline::lcfs ? lcfs_update_ : fcfs_[fcfs_head_];
  }
  // Removes front() (a node sends a copy of front(), then drops it). Requires !empty()
  // (std::logic_error).
  void drop_front() {
    if (discipline_ == QueueDiscipline::lcfs && lcfs_held_) {
      lcfs_held_ = false;
      return;
    }
    drop_fcfs_front();
  }
  QueueDiscipline discipline() const { return discipline_; }

 private:
  std::size_t push_fcfs(const Data& update);
  void drop_fcfs_front();  // or throws for an empty buffer

  // What push() touches first, then the update's head (ids, ν, the first state entries): the
  // per-sample path of an LCFS buffer reads and writes one or two cache lines.
  QueueDiscipline discipline_;
  bool lcfs_held_ = false;
  // LCFS: the one held update, kept in place (not in the deque: size() and front() of a
  // deque cost more than the copy itself on the per-sample path).
  Data lcfs_update_;
  std::size_t capacity_;
  // FCFS: a ring of fcfs_count_ updates from fcfs_head_, its elements allocated as the queue
  // grows (up to capacity_): an LCFS buffer allocates nothing (a std::deque's first block,
  // about 0.5 KiB, would be most of a node's memory).
  std::vector<Data> fcfs_;
  std::size_t fcfs_head_ = 0;
  std::size_t fcfs_count_ = 0;
};

}  // namespace ncsmac::mac
