#include "ncsmac/mac/frame_schedule.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>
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

namespace {

// Slot by slot as greedy_schedule describes; advance(predicted, k, chosen) moves the views from
// slot k, where `chosen` was picked, to slot k + 1.
template <typename Advance>
Schedule greedy_schedule_with(std::span<const LoopView> frame_start,
                              std::uint16_t frame_length_slots, SchedulingPolicy& policy,
                              TimeNs now, std::uint64_t first_slot, Advance advance) {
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
    advance(predicted, k, chosen);
  }
  return schedule;
}

}  // namespace

Schedule greedy_schedule(std::span<const LoopView> frame_start, std::uint16_t frame_length_slots,
                         SchedulingPolicy& policy, TimeNs now, std::uint64_t first_slot) {
  return greedy_schedule_with(frame_start, frame_length_slots, policy, now, first_slot,
                              [](std::vector<LoopView>& predicted, std::uint16_t, LoopId chosen) {
                                for (LoopView& view : predicted) {
                                  view.estimated_age =
                                      view.loop == chosen ? 1 : view.estimated_age + 1;
                                }
                              });
}

Schedule greedy_schedule(std::span<const LoopView> frame_start, std::uint16_t frame_length_slots,
                         SchedulingPolicy& policy, TimeNs now, std::uint64_t first_slot,
                         const GatewayAgeTracker& ages, DurationNs slot_period) {
  if (slot_period <= 0) throw std::invalid_argument("greedy_schedule: slot_period must be > 0");
  // t_i of each view's loop, as predicted: the tracker's, then the end of its chosen slot.
  std::vector<TimeNs> arrival;
  arrival.reserve(frame_start.size());
  for (const LoopView& view : frame_start) arrival.push_back(ages.freshest_arrival(view.loop));
  return greedy_schedule_with(
      frame_start, frame_length_slots, policy, now, first_slot,
      [&](std::vector<LoopView>& predicted, std::uint16_t k, LoopId chosen) {
        const TimeNs next_slot = now + static_cast<TimeNs>(k + 1) * slot_period;
        for (std::size_t i = 0; i < predicted.size(); ++i) {
          LoopView& view = predicted[i];
          if (view.loop == chosen) arrival[i] = next_slot;
          // GatewayAgeTracker::estimated_age at next_slot.
          view.estimated_age = next_slot < arrival[i]
                                   ? 1
                                   : 1 + (next_slot - arrival[i]) / ages.sample_period(view.loop);
        }
      });
}

std::optional<Schedule> greedy_schedule(GroupedRankingIndex& index,
                                        std::uint16_t frame_length_slots, TimeNs now,
                                        DurationNs slot_period) {
  if (slot_period <= 0) throw std::invalid_argument("greedy_schedule: slot_period must be > 0");
  Schedule schedule;
  // The loops chosen and their true t_i, to put back.
  std::vector<std::pair<LoopId, TimeNs>> chosen_arrivals;
  bool exact = true;
  for (std::uint16_t k = 0; k < frame_length_slots; ++k) {
    const LoopId chosen = index.best(now + static_cast<TimeNs>(k) * slot_period);
    if (chosen == no_loop) {
      exact = false;
      break;
    }
    schedule.push_back(chosen);
    const bool first_time =
        std::none_of(chosen_arrivals.begin(), chosen_arrivals.end(),
                     [chosen](const auto& entry) { return entry.first == chosen; });
    if (first_time) chosen_arrivals.emplace_back(chosen, index.arrival(chosen));
    index.set_arrival(chosen, now + static_cast<TimeNs>(k + 1) * slot_period);
  }
  for (const auto& [loop, arrival] : chosen_arrivals) index.set_arrival(loop, arrival);
  if (!exact) return std::nullopt;
  return schedule;
}

}  // namespace ncsmac::mac
