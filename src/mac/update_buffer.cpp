#include "ncsmac/mac/update_buffer.hpp"

#include <stdexcept>

namespace ncsmac::mac {

UpdateBuffer::UpdateBuffer(QueueDiscipline discipline, std::size_t fcfs_capacity)
    : discipline_(discipline), capacity_(discipline == QueueDiscipline::lcfs ? 1 : fcfs_capacity) {
  if (capacity_ == 0) throw std::invalid_argument("UpdateBuffer: FCFS capacity must be >= 1");
}

std::size_t UpdateBuffer::push(const Data& update) {
  std::size_t pushed_out = 0;
  if (capacity_ == 1 && updates_.size() == 1) {
    // LCFS: the new update replaces the held one. Assigned in place, which reuses the state
    // vector's storage (no allocation per sample).
    assign_data(updates_.front(), update);
    ++discarded_;
    return 1;
  }
  if (updates_.size() == capacity_) {
    updates_.pop_front();
    ++discarded_;
    pushed_out = 1;
  }
  updates_.push_back(update);
  return pushed_out;
}

Data UpdateBuffer::pop() {
  if (updates_.empty()) throw std::logic_error("UpdateBuffer::pop on an empty buffer");
  Data update = std::move(updates_.front());
  updates_.pop_front();
  return update;
}

}  // namespace ncsmac::mac
