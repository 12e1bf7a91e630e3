// The slot starts a slotted random-access node acts on (paper, section "MAC Protocols",
// slotted ALOHA and ADRA: a node decides "when a slot begins"). Wraps the node's SlotClock,
// which it learns from the GW's beacons only (subsection "Synchronization"), and hands out
// every slot index at most once, so that a beacon arriving just after the node's own count
// reached that slot never makes the node act twice in one slot.
//
// A frame's first slot is handed out only after that frame's beacon (SlotClock::awaits_beacon):
// the GW sends the beacon at the frame's start, and a node whose own count runs ahead of a late
// beacon would otherwise transmit while the GW is still sending it (the GW, half-duplex, loses
// the data frame; the node, sending, loses the beacon). Such a slot's next_wakeup() is the start
// of the slot after it: if the beacon has not come by then, the slot passes without the node
// acting in it (slots_without_beacon()).
//
// Order of events at a beacon for slot k heard at `now`:
//   - the grid becomes "slot k starts at now" (SlotClock::on_beacon);
//   - if slot k has not been handed out yet, the next wakeup is now, so the runtime's
//     handle_timer(now) that follows acts on slot k at the beacon's own instant;
//   - if slot k (or a later one) was already handed out (the node's count ran a little ahead
//     of the beacon before it reached a frame's first slot), the next wakeup is the start, on
//     the new grid, of the first slot not handed out yet. Slot indices come from one GW that
//     counts up, so this never waits for long.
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

  // When the first slot not handed out yet can be acted on: its start, or for a frame's first
  // slot still awaiting its beacon the start of the slot after it; nullopt before the first
  // beacon. Inline and cached: a node reads it after every call into it.
  std::optional<TimeNs> next_wakeup() const {
    if (!clock_.synchronised()) return std::nullopt;
    return next_slot_start_;
  }

  // The slot to act on at `now`, if now ≥ next_wakeup(): the slot that contains `now`; it is
  // then handed out and next_wakeup() moves on. The slots before it that were not handed out
  // pass: a frame's first slot whose beacon did not come counts in slots_without_beacon(), any
  // other (a runtime that woke the node late) in slots_skipped(). When the slot that contains
  // `now` is a frame's first slot still awaiting its beacon, the slots before it pass and
  // nothing is handed out (nullopt; next_slot() is then that slot). nullopt, changing nothing,
  // for an early or unsynchronised call.
  std::optional<std::uint64_t> take_slot(TimeNs now) {
    if (!clock_.synchronised() || now < next_slot_start_) return std::nullopt;
    // Woken within next_slot_ itself (the common case): that slot, without slot_at's division.
    if (!awaiting_beacon_ && now - next_slot_start_ < clock_.slot_duration()) {
      return hand_out(next_slot_);
    }
    return take_slot_containing(now);
  }

  // When a node may act on `slot` ≥ next_slot(), on the current grid: its start, or for a
  // frame's first slot awaiting its beacon the next slot's start (next_wakeup() for it).
  // Requires synchronised() (std::logic_error).
  TimeNs wakeup_for(std::uint64_t slot) const {
    return clock_.slot_start(clock_.awaits_beacon(slot) ? slot + 1 : slot);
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

  // Hands out, as pass_slots_before does, every slot that started before `now` (a frame's first
  // slot awaiting its beacon: whose next slot started before `now`); returns how many (none
  // before the first beacon). Inline: a node that is not woken at every slot calls it at
  // every call, and one or two slots have passed in the common case, stepped without a
  // division.
  std::uint64_t pass_slots_started_before(TimeNs now) {
    if (!clock_.synchronised() || next_slot_start_ >= now) return 0;
    std::uint64_t passed = 0;
    do {
      if (++passed > 2) return passed - 1 + pass_slots_before(first_slot_open_at(now));
      set_next_slot(next_slot_ + 1);
    } while (next_slot_start_ < now);
    any_slot_taken_ = true;
    return passed;
  }

  const SlotClock& clock() const { return clock_; }
  bool synchronised() const { return clock_.synchronised(); }
  // Slots whose start passed without a take_slot call inside them, since construction.
  std::uint64_t slots_skipped() const { return slots_skipped_; }
  // Frames' first slots that take_slot passed because their beacon had not come by the start
  // of the next slot, since construction: slots the node waited in to act (one passed over
  // by pass_slots_before or pass_slots_started_before, not woken for, is not counted).
  std::uint64_t slots_without_beacon() const { return slots_without_beacon_; }

 private:
  // take_slot past the common case: a late call, or next_slot_ awaiting its beacon.
  std::optional<std::uint64_t> take_slot_containing(TimeNs now);
  // The first slot at `now` that has not begun for the node: the first starting at or after
  // `now`, or the one containing `now` if that awaits its beacon. Requires synchronised().
  std::uint64_t first_slot_open_at(TimeNs now) const;
  // Hands out `slot` (≥ next_slot_), counting the slots passed over.
  std::uint64_t hand_out(std::uint64_t slot) {
    if (slot != next_slot_) count_passed(slot);
    set_next_slot(slot + 1);
    any_slot_taken_ = true;
    return slot;
  }
  // Counts the slots from next_slot_ up to `slot` (excluded) as skipped or without beacon.
  void count_passed(std::uint64_t slot);
  void set_next_slot(std::uint64_t slot) {
    next_slot_ = slot;
    awaiting_beacon_ = clock_.awaits_beacon(slot);
    next_slot_start_ = wakeup_for(slot);
  }

  SlotClock clock_;
  std::uint64_t next_slot_ = 0;  // first slot not handed out yet; meaningful once synchronised
  // When next_slot_ can be acted on: its start, or (awaiting_beacon_) the next slot's start.
  TimeNs next_slot_start_ = 0;
  bool awaiting_beacon_ = false;  // clock_.awaits_beacon(next_slot_), kept with it
  bool any_slot_taken_ = false;
  std::uint64_t slots_skipped_ = 0;
  std::uint64_t slots_without_beacon_ = 0;
};

}  // namespace ncsmac::mac
