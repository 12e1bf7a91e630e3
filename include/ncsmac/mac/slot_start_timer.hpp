// The slot starts a slotted random-access node acts on (paper, section "MAC Protocols",
// slotted ALOHA and ADRA: a node decides "when a slot begins"). Wraps the node's SlotClock,
// which it learns from the GW's beacons only (subsection "Synchronization"), and hands out
// every slot index at most once, so that a beacon arriving just after the node's own count
// reached that slot never makes the node act twice in one slot.
//
// Order of events at a beacon for slot k heard at `now`:
//   - the grid becomes "slot k starts at now" (SlotClock::on_beacon);
//   - if slot k has not been handed out yet, the next wakeup is now, so the runtime's
//     handle_timer(now) that follows acts on slot k at the beacon's own instant;
//   - if slot k (or a later one) was already handed out (the node's count ran a little ahead
//     of the beacon), the next wakeup is the start, on the new grid, of the first slot not
//     handed out yet. Slot indices come from one GW that counts up, so this never waits for
//     long.
// Between beacons and through lost ones the node keeps counting on its last grid.
#pragma once

#include <cstdint>
#include <optional>

#include "ncsmac/core/time.hpp"
#include "ncsmac/mac/frame.hpp"
#include "ncsmac/mac/mac_stats.hpp"
#include "ncsmac/mac/slot_clock.hpp"

namespace ncsmac::mac {

class SlotStartTimer {
 public:
  // Takes `frame` if it is a beacon from the GW to everyone (source gateway_address,
  // destination broadcast_address, slot duration ≥ 1 µs) and re-synchronises on it; returns
  // whether it did. Any other frame leaves the timer unchanged.
  bool on_frame(TimeNs now, const Frame& frame);
  // Counts in `stats` a frame the node had no use for, on_frame included: a beacon with a slot
  // duration of 0 breaks the frame limits (frames_rejected), any other is ignored.
  static void count_unused(MacStats& stats, const Frame& frame) {
    const auto* beacon = std::get_if<Beacon>(&frame.payload);
    ++(beacon != nullptr && beacon->slot_duration_us == 0 ? stats.frames_rejected
                                                          : stats.frames_ignored);
  }

  // Start of the first slot not handed out yet; nullopt before the first beacon. Inline and
  // cached: a node reads it after every call into it.
  std::optional<TimeNs> next_wakeup() const {
    if (!clock_.synchronised()) return std::nullopt;
    return next_slot_start_;
  }

  // The slot to act on at `now`, if now ≥ next_wakeup(): the latest slot started at or before
  // `now` (a runtime that wakes the node late skips the slots in between, counted by
  // slots_skipped()); it is then handed out and next_wakeup() moves to the following slot's
  // start. nullopt, changing nothing, for an early or unsynchronised call.
  std::optional<std::uint64_t> take_slot(TimeNs now) {
    if (!clock_.synchronised() || now < next_slot_start_) return std::nullopt;
    // Woken within next_slot_ itself (the common case): that slot, without slot_at's division.
    if (now - next_slot_start_ < clock_.slot_duration()) return hand_out(next_slot_);
    // now ≥ the start of next_slot_ ≥ the synchronising slot's start, so slot_at has a value.
    return hand_out(clock_.slot_at(now).value());
  }

  // The first slot not handed out yet (meaningful once synchronised).
  std::uint64_t next_slot() const { return next_slot_; }
  // Hands out every slot before `slot` at once, without a take_slot call inside each (a node
  // that decided them in advance, or one that was not woken while it had nothing to do); they
  // are not counted as skipped. Returns how many; none when `slot` ≤ next_slot(). Requires
  // synchronised() (std::logic_error).
  std::uint64_t pass_slots_before(std::uint64_t slot) {
    if (slot <= next_slot_) return 0;
    const std::uint64_t passed = slot - next_slot_;
    set_next_slot(slot);
    any_slot_taken_ = true;
    return passed;
  }

  // Hands out, as pass_slots_before does, every slot that started before `now`; returns how
  // many (none before the first beacon). Inline: a node that is not woken at every slot
  // calls it at every call, and one or two slots have passed in the common case, stepped
  // without a division.
  std::uint64_t pass_slots_started_before(TimeNs now) {
    if (!clock_.synchronised() || next_slot_start_ >= now) return 0;
    std::uint64_t passed = 0;
    do {
      if (++passed > 2) return passed - 1 + pass_slots_before(clock_.next_slot(now).value());
      set_next_slot(next_slot_ + 1);
    } while (next_slot_start_ < now);
    any_slot_taken_ = true;
    return passed;
  }

  const SlotClock& clock() const { return clock_; }
  bool synchronised() const { return clock_.synchronised(); }
  // Slots whose start passed without a take_slot call inside them, since construction.
  std::uint64_t slots_skipped() const { return slots_skipped_; }

 private:
  // Hands out `slot` (≥ next_slot_), counting the slots passed over.
  std::uint64_t hand_out(std::uint64_t slot) {
    slots_skipped_ += slot - next_slot_;
    set_next_slot(slot + 1);
    any_slot_taken_ = true;
    return slot;
  }
  void set_next_slot(std::uint64_t slot) {
    next_slot_ = slot;
    next_slot_start_ = clock_.slot_start(slot);
  }

  SlotClock clock_;
  std::uint64_t next_slot_ = 0;  // first slot not handed out yet; meaningful once synchronised
  TimeNs next_slot_start_ = 0;   // clock_.slot_start(next_slot_), kept with it
  bool any_slot_taken_ = false;
  std::uint64_t slots_skipped_ = 0;
};

}  // namespace ncsmac::mac
