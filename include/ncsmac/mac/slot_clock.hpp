// A node's view of the slot grid, learnt only from beacons (paper subsection
// "Synchronization": on a beacon a node marks the current time as the start of the frame and
// takes the slot index, slot duration and frame length from the payload). Between beacons,
// and through lost ones, it keeps counting slots from the last beacon it heard.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "ncsmac/core/time.hpp"
#include "ncsmac/mac/frame.hpp"

namespace ncsmac::mac {

class SlotClock {
 public:
  // Re-synchronises: slot `beacon.slot_index` starts at `now`. Keeps the beacon's schedule.
  void on_beacon(TimeNs now, const Beacon& beacon);

  bool synchronised() const { return slot_duration_ns_ > 0; }
  DurationNs slot_duration() const { return slot_duration_ns_; }
  std::uint16_t frame_length_slots() const { return frame_length_slots_; }

  // The absolute index of the slot that contains `now` (nullopt before the first beacon or
  // before the synchronising slot started).
  std::optional<std::uint64_t> slot_at(TimeNs now) const {
    if (!synchronised() || now < sync_time_) return std::nullopt;
    return sync_slot_ + static_cast<std::uint64_t>((now - sync_time_) / slot_duration_ns_);
  }
  // When slot `slot` starts on this node's grid. Requires synchronised() (std::logic_error).
  TimeNs slot_start(std::uint64_t slot) const {
    if (!synchronised()) throw_unsynchronised();
    const auto offset = static_cast<TimeNs>(slot) - static_cast<TimeNs>(sync_slot_);
    return sync_time_ + offset * slot_duration_ns_;
  }
  // The first slot starting at or after `now` (nullopt before the first beacon).
  std::optional<std::uint64_t> next_slot(TimeNs now) const;
  // Whether `slot` is the first slot of a frame after the last beacon's own: a node acts in it
  // only once that frame's beacon has arrived (the beacon then re-synchronises the clock on
  // it, and the slot is no longer after the last beacon's), so that a node whose count runs
  // ahead of a late beacon never transmits while the GW sends it. False before the first
  // beacon and for a frame length of 0.
  bool awaits_beacon(std::uint64_t slot) const {
    return frame_length_slots_ != 0 && slot > sync_slot_ &&
           (slot - sync_slot_) % frame_length_slots_ == 0;
  }
  // How many slots in [from, to) await their beacon (awaits_beacon).
  std::uint64_t count_awaiting_beacon(std::uint64_t from, std::uint64_t to) const;

  // The loop the last received beacon scheduled in `slot`, if `slot` lies in that beacon's
  // frame and the beacon carried a schedule; no_loop for an unassigned slot.
  std::optional<LoopId> scheduled_loop(std::uint64_t slot) const;
  // The first slot after the last beacon's schedule (its first slot when it had none).
  std::uint64_t schedule_end() const { return sync_slot_ + schedule_.size(); }
  // The first slot in [from, schedule_end()) that the schedule gives to `loop`, if any.
  std::optional<std::uint64_t> first_scheduled_slot(LoopId loop, std::uint64_t from) const;

 private:
  [[noreturn]] static void throw_unsynchronised();

  TimeNs sync_time_ = 0;
  std::uint64_t sync_slot_ = 0;
  DurationNs slot_duration_ns_ = 0;
  std::uint16_t frame_length_slots_ = 0;
  std::vector<LoopId> schedule_;  // of the frame starting at sync_slot_
};

}  // namespace ncsmac::mac
