#include "ncsmac/mac/update_buffer.hpp"

#include <stdexcept>

namespace ncsmac::mac {

UpdateBuffer::UpdateBuffer(QueueDiscipline discipline, std::size_t fcfs_capacity)
    : discipline_(discipline), capacity_(discipline == QueueDiscipline::lcfs ? 1 : fcfs_capacity) {
  if (capacity_ == 0) throw std::invalid_argument("UpdateBuffer: FCFS capacity must be >= 1");
}

std::size_t UpdateBuffer::push_fcfs(const Data& update) {
  std::size_t pushed_out = 0;
  if (updates_.size() == capacity_) {
    updates_.pop_front();
    pushed_out = 1;
  }
  updates_.push_back(update);
  return pushed_out;
}

void UpdateBuffer::drop_fcfs_front() {
  if (empty()) throw std::logic_error("UpdateBuffer::drop_front on an empty buffer");
  updates_.pop_front();
}

}  // namespace ncsmac::mac
