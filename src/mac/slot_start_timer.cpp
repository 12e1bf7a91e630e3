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
  next_slot_ = any_slot_taken_ ? std::max(next_slot_, beacon->slot_index) : beacon->slot_index;
  return true;
}

std::optional<TimeNs> SlotStartTimer::next_wakeup() const {
  if (!clock_.synchronised()) return std::nullopt;
  return clock_.slot_start(next_slot_);
}

std::optional<std::uint64_t> SlotStartTimer::take_slot(TimeNs now) {
  if (!clock_.synchronised() || now < clock_.slot_start(next_slot_)) return std::nullopt;
  // now ≥ the start of next_slot_ ≥ the synchronising slot's start, so slot_at has a value.
  const std::uint64_t slot = clock_.slot_at(now).value();
  slots_skipped_ += slot - next_slot_;
  next_slot_ = slot + 1;
  any_slot_taken_ = true;
  return slot;
}

}  // namespace ncsmac::mac
