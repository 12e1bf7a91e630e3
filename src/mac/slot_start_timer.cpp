#include "ncsmac/mac/slot_start_timer.hpp"

#include <algorithm>
#include <variant>

namespace ncsmac::mac {

bool SlotStartTimer::on_frame(TimeNs now, const Frame& frame) {
  const auto* beacon = std::get_if<Beacon>(&frame.payload);
  if (beacon == nullptr || frame.header.source != gateway_address ||
      frame.header.destination != broadcast_address || beacon->slot_duration_us == 0) {
    return false;
  }
  clock_.on_beacon(now, *beacon);
  set_next_slot(any_slot_taken_ ? std::max(next_slot_, beacon->slot_index) : beacon->slot_index);
  return true;
}

std::optional<std::uint64_t> SlotStartTimer::take_slot_containing(TimeNs now) {
  // now ≥ the start of next_slot_ ≥ the synchronising slot's start, so slot_at has a value,
  // and the slot containing now is not before next_slot_.
  const std::uint64_t slot = clock_.slot_at(now).value();
  if (!clock_.awaits_beacon(slot)) return hand_out(slot);
  count_passed(slot);
  set_next_slot(slot);
  any_slot_taken_ = true;
  return std::nullopt;
}

std::uint64_t SlotStartTimer::first_slot_open_at(TimeNs now) const {
  const std::uint64_t next = clock_.next_slot(now).value();
  // The slot before `next` contains now; awaiting its beacon, it has not begun for the node.
  return next > next_slot_ && clock_.awaits_beacon(next - 1) ? next - 1 : next;
}

void SlotStartTimer::count_passed(std::uint64_t slot) {
  const std::uint64_t without_beacon = clock_.count_awaiting_beacon(next_slot_, slot);
  slots_without_beacon_ += without_beacon;
  slots_skipped_ += slot - next_slot_ - without_beacon;
}

}  // namespace ncsmac::mac
