#include "ncsmac/mac/frame_schedule.hpp"

#include <stdexcept>
#include <vector>

namespace ncsmac::mac {

LoopId round_robin_loop(std::uint64_t slot, std::size_t loop_count) {
  if (loop_count == 0 || loop_count > max_loop_id) {
    throw std::invalid_argument("round_robin_loop: loop_count must be in 1..max_loop_id");
  }
  return static_cast<LoopId>(slot % loop_count + 1);
}

Schedule round_robin_schedule(std::uint64_t first_slot, std::uint16_t frame_length_slots,
                              std::size_t loop_count) {
  Schedule schedule;
  for (std::uint64_t k = 0; k < frame_length_slots; ++k) {
    schedule.push_back(round_robin_loop(first_slot + k, loop_count));
  }
  return schedule;
}

Schedule greedy_schedule(std::span<const LoopView> frame_start, std::uint16_t frame_length_slots,
                         SchedulingPolicy& policy, TimeNs now, std::uint64_t first_slot) {
  Schedule schedule;
  if (!policy.reads_views()) {
    for (std::uint16_t k = 0; k < frame_length_slots; ++k) {
      schedule.push_back(policy.select(now, first_slot + k, frame_start));
    }
    return schedule;
  }
  std::vector<LoopView> predicted(frame_start.begin(), frame_start.end());
  for (std::uint16_t k = 0; k < frame_length_slots; ++k) {
    const LoopId chosen = policy.select(now, first_slot + k, predicted);
    schedule.push_back(chosen);
    for (LoopView& view : predicted) {
      view.estimated_age = view.loop == chosen ? 1 : view.estimated_age + 1;
    }
  }
  return schedule;
}

}  // namespace ncsmac::mac
