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
                         const RankingPolicy& policy) {
  // select(predicted, policy) slot by slot, with log r computed once per loop (the
  // prediction keeps each loop's reliability for the whole frame): the same scores, the same
  // comparisons and tie-breaks, without a log per loop and slot.
  std::vector<LoopView> predicted(frame_start.begin(), frame_start.end());
  std::vector<double> log_r(predicted.size());
  for (std::size_t i = 0; i < predicted.size(); ++i) {
    log_r[i] = policy.log_reliability_term(predicted[i]);
  }
  Schedule schedule;
  for (std::uint16_t k = 0; k < frame_length_slots; ++k) {
    LoopArgmax argmax;
    for (std::size_t i = 0; i < predicted.size(); ++i) {
      const double log_f = policy.log_metric(predicted[i]);
      argmax.offer(predicted[i].loop, policy.channel_aware ? log_r[i] + log_f : log_f);
    }
    const LoopId chosen = argmax.best;
    schedule.push_back(chosen);
    for (LoopView& view : predicted) {
      view.estimated_age = view.loop == chosen ? 1 : view.estimated_age + 1;
    }
  }
  return schedule;
}

}  // namespace ncsmac::mac
