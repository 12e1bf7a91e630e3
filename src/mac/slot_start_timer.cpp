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

}  // namespace ncsmac::mac
