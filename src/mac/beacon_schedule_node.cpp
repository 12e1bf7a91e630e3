#include "ncsmac/mac/beacon_schedule_node.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

#include "ncsmac/mac/frame_schedule.hpp"

namespace ncsmac::mac {

BeaconScheduleNode::BeaconScheduleNode(LoopId loop, BeaconScheduleNodeConfig config)
    : loop_(loop), buffer_(config.queue, config.fcfs_capacity), config_(config) {
  if (loop == no_loop || loop > max_loop_id) {
    throw std::invalid_argument("BeaconScheduleNode: loop must be in 1..max_loop_id, got " +
                                std::to_string(loop));
  }
  if (config_.round_robin_loop_count != 0 && config_.round_robin_loop_count < loop) {
    throw std::invalid_argument("BeaconScheduleNode: round_robin_loop_count " +
                                std::to_string(config_.round_robin_loop_count) +
                                " leaves out loop " + std::to_string(loop));
  }
}

bool BeaconScheduleNode::handle_update(TimeNs now, const Data& update, MacActions&) {
  time_.enter(now, "BeaconScheduleNode", loop_, "handle_update");
  ++stats_.updates_received;
  stats_.updates_dropped += buffer_.push(update);
  // A sample changes neither the clock nor the slots decided, only `now`; while now has not
  // passed the start of the slot where the last walk ended (made at walk_made_at_ ≤ now),
  // that walk is what a new one would find: next_slot(now) lies between its start and its end.
  if (walk_valid_ && walk_made_at_ <= now && now <= walk_end_start_) return false;
  // A due wakeup (a runtime late for this loop's slot) stays for handle_timer, which decides the
  // slot that contains now: moved on from here, it would pass over that slot.
  if (next_wakeup_ && *next_wakeup_ <= now) return false;
  update_wakeup(now);
  return true;
}

inline std::uint32_t BeaconScheduleNode::quiet_samples(TimeNs first, DurationNs period,
                                                std::uint32_t count) const {
  const auto due = [this](TimeNs at) { return next_wakeup_ && *next_wakeup_ <= at; };
  if (due(first)) return count;
  if (!walk_valid_ || walk_made_at_ > first || first > walk_end_start_) return 0;
  const auto within = static_cast<std::uint64_t>((walk_end_start_ - first) / period) + 1;
  if (within >= count) return count;
  // The first sample past the walk's validity is quiet only if the wakeup is due by then.
  return due(first + static_cast<DurationNs>(within) * period) ? count : static_cast<std::uint32_t>(within);
}

std::uint32_t BeaconScheduleNode::handle_updates(TimeNs first, DurationNs period,
                                                 std::uint32_t count, Data& update,
                                                 MacActions& out) {
  if (count == 0) return 0;
  if (buffer_.discipline() != QueueDiscipline::lcfs) {
    return NodeMac::handle_updates(first, period, count, update, out);
  }
  time_.enter(first, "BeaconScheduleNode", loop_, "handle_update");
  const std::uint32_t quiet = quiet_samples(first, period, count);
  if (quiet > 0) {
    // Each of the quiet samples but the last is replaced by the next one, unsent.
    const std::uint32_t replaced = quiet - 1;
    update.update_sequence += replaced;
    update.generation_step += replaced;
    time_.enter(first + static_cast<DurationNs>(replaced) * period, "BeaconScheduleNode", loop_,
                "handle_update");
    stats_.updates_received += quiet;
    stats_.updates_dropped += replaced + buffer_.push(update);
    if (quiet == count) return count;
    ++update.update_sequence;
    ++update.generation_step;
  }
  handle_update(first + static_cast<DurationNs>(quiet) * period, update, out);  // true: not quiet
  return quiet;
}

void BeaconScheduleNode::handle_frame(TimeNs now, const Frame& frame, MacActions& out) {
  time_.enter(now, "BeaconScheduleNode", loop_, "handle_frame");
  ++stats_.frames_received;
  const auto* beacon = std::get_if<Beacon>(&frame.payload);
  if (beacon == nullptr || frame.header.source != gateway_address) {
    ++stats_.frames_ignored;
    return;
  }
  if (beacon->slot_duration_us == 0) {  // breaks the frame limits
    ++stats_.frames_rejected;
    return;
  }
  // A beacon from before the slots already decided means the GW's grid restarted.
  if (decided_through_ && beacon->slot_index < *decided_through_) decided_through_.reset();
  clock_.on_beacon(now, *beacon);
  walk_valid_ = false;
  decide(beacon->slot_index, out);
  update_wakeup(now);
}

std::optional<TimeNs> BeaconScheduleNode::unnamed_quiet_until(TimeNs now, const Frame& frame) const {
  const auto* beacon = std::get_if<Beacon>(&frame.payload);
  if (beacon == nullptr || frame.header.source != gateway_address ||
      beacon->slot_duration_us == 0 || beacon->schedule.empty()) {
    return std::nullopt;
  }
  constexpr TimeNs kNever = std::numeric_limits<TimeNs>::max();
  if (config_.round_robin_loop_count == 0) return kNever;
  // Offsets from the beacon's slot; the schedule covers offsets below its size. A frame's
  // first slot awaits its beacon, its last stays unused through a lost beacon (is_mine): of
  // three consecutive offsets one is neither once a frame has 3 slots or more.
  const std::uint64_t length = beacon->frame_length_slots;
  const auto frame_start = [length](std::uint64_t offset) { return length != 0 && offset % length == 0; };
  std::uint64_t offset = beacon->schedule.size();
  for (int step = 0; step < 3; ++step, ++offset) {
    if (!frame_start(offset) && !frame_start(offset + 1)) {
      return now + static_cast<TimeNs>(offset) * static_cast<TimeNs>(beacon->slot_duration_us) * kMicrosecond;
    }
  }
  return kNever;
}

void BeaconScheduleNode::handle_timer(TimeNs now, MacActions& out) {
  time_.enter(now, "BeaconScheduleNode", loop_, "handle_timer");
  // An early call (a clock that stood still, a spurious wakeup) does nothing: the slot at
  // `now` may be this loop's, but it was passed over when the wakeup moved on.
  if (!next_wakeup_ || now < *next_wakeup_) return;
  if (const auto slot = clock_.slot_at(now)) decide(*slot, out);
  update_wakeup(now);
}

std::optional<bool> BeaconScheduleNode::is_mine(std::uint64_t slot) const {
  if (const auto scheduled = clock_.scheduled_loop(slot)) return *scheduled == loop_;
  // A frame's first slot waits for its beacon, even where eq. roundrobin could decide it.
  if (clock_.awaits_beacon(slot)) return std::nullopt;
  if (config_.round_robin_loop_count > 0) {
    // Counting through a lost beacon, the grid may lag the GW's (a late beacon moves it): a
    // frame sent in the slot before the next beacon could then run into that beacon and hide
    // it from every node, frame after frame. That slot stays unused.
    if (clock_.awaits_beacon(slot + 1)) return false;
    return round_robin_loop(slot, config_.round_robin_loop_count) == loop_;
  }
  return std::nullopt;
}

void BeaconScheduleNode::decide(std::uint64_t slot, MacActions& out) {
  if (decided_through_ && slot <= *decided_through_) return;
  const std::optional<bool> mine = is_mine(slot);
  if (!mine) return;  // MEF without this frame's beacon: silent, and the slot stays open
  decided_through_ = slot;
  walk_valid_ = false;
  if (!*mine || buffer_.empty()) return;
  out.transmit.emplace_back(MacHeader{next_sequence_++, node_address(loop_), gateway_address},
                            buffer_.front());
  buffer_.drop_front();
  ++stats_.data_frames_sent;
}

void BeaconScheduleNode::update_wakeup(TimeNs now) {
  // A walk that ends where the node cannot know ends so from any later start, until a beacon
  // changes the clock: valid for every slot and time from here on.
  constexpr std::uint64_t kEveryLaterSlot = std::numeric_limits<std::uint64_t>::max();
  constexpr TimeNs kEveryLaterTime = std::numeric_limits<TimeNs>::max();
  const auto first = clock_.next_slot(now);
  if (!first) {  // before the first beacon
    next_wakeup_.reset();
    walk_valid_ = true;
    walk_made_at_ = now;
    walk_end_start_ = kEveryLaterTime;
    walk_start_ = 0;
    walk_end_ = kEveryLaterSlot;
    return;
  }
  std::uint64_t slot = decided_through_ ? std::max(*first, *decided_through_ + 1) : *first;
  if (walk_valid_ && walk_start_ <= slot && slot <= walk_end_) return;  // the same walk's end
  next_wakeup_.reset();
  walk_valid_ = false;
  const std::uint64_t start = slot;
  const auto remember = [&](std::uint64_t end) {
    walk_valid_ = true;
    walk_made_at_ = now;
    walk_end_start_ = end == kEveryLaterSlot ? kEveryLaterTime : clock_.slot_start(end);
    walk_start_ = start;
    walk_end_ = end;
  };
  // The slots the node can judge: the rest of the last beacon's frame, whose schedule names
  // each slot's loop, then (RR) two round-robin cycles beyond it. Frames' first slots wait for
  // their beacon; unless every slot of this loop is one (N a multiple of the frame length),
  // those cycles hold one that is not. Every slot before the one found is not this loop's, or
  // a frame's first.
  const std::uint64_t horizon = slot + max_frame_length_slots + 2 * config_.round_robin_loop_count;
  if (slot < clock_.schedule_end()) {
    if (const auto mine = clock_.first_scheduled_slot(loop_, slot)) {
      if (*mine < horizon) {
        next_wakeup_ = clock_.slot_start(*mine);
        remember(*mine);
      }
      return;
    }
    slot = clock_.schedule_end();
  }
  if (slot >= horizon) return;
  if (config_.round_robin_loop_count == 0) {
    remember(kEveryLaterSlot);  // MEF past the beacon's frame: silent until the next beacon
    return;
  }
  // Past the last beacon's schedule eq. roundrobin decides every slot: this loop's next one.
  const std::uint64_t count = config_.round_robin_loop_count;
  slot += (static_cast<std::uint64_t>(loop_) - 1 + count - slot % count) % count;
  // Past a frame's first slot (it waits for its beacon) and its last (left unused, is_mine).
  while (slot < horizon && (clock_.awaits_beacon(slot) || clock_.awaits_beacon(slot + 1))) {
    slot += count;
  }
  if (slot < horizon) {
    next_wakeup_ = clock_.slot_start(slot);
    remember(slot);
  }
}

}  // namespace ncsmac::mac
