#include "ncsmac/mac/update_buffer.hpp"

#include <algorithm>
#include <stdexcept>

namespace ncsmac::mac {

UpdateBuffer::UpdateBuffer(QueueDiscipline discipline, std::size_t fcfs_capacity)
    : discipline_(discipline), capacity_(discipline == QueueDiscipline::lcfs ? 1 : fcfs_capacity) {
  if (capacity_ == 0) throw std::invalid_argument("UpdateBuffer: FCFS capacity must be >= 1");
}

std::size_t UpdateBuffer::push_fcfs(const Data& update) {
  std::size_t pushed_out = 0;
  if (fcfs_count_ == capacity_) {
    drop_fcfs_front();
    pushed_out = 1;
  }
  if (fcfs_count_ == fcfs_.size()) {
    // Full below capacity_: a larger ring, its updates in order from element 0.
    std::vector<Data> grown(std::min(capacity_, std::max<std::size_t>(4, 2 * fcfs_.size())));
    for (std::size_t k = 0; k < fcfs_count_; ++k) {
      grown[k] = fcfs_[(fcfs_head_ + k) % fcfs_.size()];
    }
    fcfs_ = std::move(grown);
    fcfs_head_ = 0;
  }
  fcfs_[(fcfs_head_ + fcfs_count_) % fcfs_.size()] = update;
  ++fcfs_count_;
  return pushed_out;
}

void UpdateBuffer::drop_fcfs_front() {
  if (empty()) throw std::logic_error("UpdateBuffer::drop_front on an empty buffer");
  fcfs_head_ = (fcfs_head_ + 1) % fcfs_.size();
  --fcfs_count_;
}

}  // namespace ncsmac::mac
