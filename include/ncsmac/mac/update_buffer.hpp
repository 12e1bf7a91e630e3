// A node's transmit buffer of status updates (paper section "Network": LCFS with a single
// update by default, since an older update never helps the controller once a newer one
// exists; FCFS as an option, for comparisons).
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>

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

  // Stores `update`; returns how many stored updates it pushed out (0 or 1).
  std::size_t push(const Data& update);
  bool empty() const { return updates_.empty(); }
  std::size_t size() const { return updates_.size(); }
  // The update to send next (LCFS: the only one; FCFS: the oldest). Requires !empty().
  const Data& front() const { return updates_.front(); }
  // Removes and returns front(). Requires !empty().
  Data pop();
  // Updates replaced (LCFS) or dropped (FCFS) without being sent, since construction.
  std::uint64_t discarded() const { return discarded_; }
  QueueDiscipline discipline() const { return discipline_; }

 private:
  QueueDiscipline discipline_;
  std::size_t capacity_;
  std::deque<Data> updates_;
  std::uint64_t discarded_ = 0;
};

}  // namespace ncsmac::mac
