// The schedule a beacon carries for one frame of slots (paper, "Round Robin" and "Maximum Error
// First"): one loop id per slot, computed by the GW at the frame's start. Free functions, so
// that the GW, its tests and any analysis compute the same schedule.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "ncsmac/core/time.hpp"
#include "ncsmac/mac/frame.hpp"
#include "ncsmac/mac/gateway_age_tracker.hpp"
#include "ncsmac/mac/grouped_ranking_index.hpp"
#include "ncsmac/mac/loop_view.hpp"
#include "ncsmac/mac/scheduling_policy.hpp"

namespace ncsmac::mac {

// eq. roundrobin with absolute slot indices from 0: slot s belongs to loop (s mod N) + 1, so
// the order continues across frames (slot 0 → loop 1, slot N → loop 1 again). The paper counts
// slots from t = 1 with i*[1] = 1; this is the same rule on a grid that starts at 0.
LoopId round_robin_loop(std::uint64_t slot, std::size_t loop_count);

// The round-robin schedule of the frame whose first slot is `first_slot`. Both schedules
// have frame_length_slots ≤ max_frame_length_slots entries (std::length_error beyond).
Schedule round_robin_schedule(std::uint64_t first_slot, std::uint16_t frame_length_slots,
                              std::size_t loop_count);

// A frame's schedule from a scheduling policy, slot by slot (paper, MEF: the GW "allocates each
// of those 20 slots in advance as if all transmissions were to be successful"): slot k goes to
// policy.select(now, first_slot + k, predicted views); then every loop's predicted age grows
// by one slot and the chosen loop's becomes 1. `frame_start` holds each loop's view at the
// frame's start (Δ̃ from the GatewayAgeTracker, r from ChannelReliability), or only the loop
// ids when the policy does not read_views() (nothing is predicted then); reliabilities are
// kept for the whole frame. Assumes one slot = one sampling period (the paper: both 10 ms).
// With RoundRobinPolicy this is round_robin_schedule(first_slot, ...) (eq. roundrobin); with mef()
// eq. mef.
Schedule greedy_schedule(std::span<const LoopView> frame_start, std::uint16_t frame_length_slots,
                         SchedulingPolicy& policy, TimeNs now = 0, std::uint64_t first_slot = 0);

// The same with each loop's Δ̃ in its own sampling period (GatewayAgeTracker::sample_period):
// `frame_start` holds the views of `ages` at `now`; at slot k, time now + k · slot_period, a
// loop's predicted Δ̃ is the tracker's then, and a loop chosen at slot k counts as received at
// now + (k + 1) · slot_period. With every loop at slot_period this is the schedule above (Δ̃
// grows by one a slot, the chosen loop's is 1 at the next slot); a loop at twice that period
// ages one step every two slots.
Schedule greedy_schedule(std::span<const LoopView> frame_start, std::uint16_t frame_length_slots,
                         SchedulingPolicy& policy, TimeNs now, std::uint64_t first_slot,
                         const GatewayAgeTracker& ages, DurationNs slot_period);

// The schedule above for a policy of the ranking family, from an index that holds the loops'
// arrivals and log r at `now` (GroupedRankingIndex, refreshed at `now`): slot k goes to
// index.best(now + k · slot_period), and the chosen loop counts as received at the end of
// its slot, so the same schedule, ties included, in O(L (G + log N)) instead of O(L N).
// nullopt when the index cannot tell (then build the views). The index is left as it was.
std::optional<Schedule> greedy_schedule(GroupedRankingIndex& index,
                                        std::uint16_t frame_length_slots, TimeNs now,
                                        DurationNs slot_period);

}  // namespace ncsmac::mac
