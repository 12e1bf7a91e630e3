#include "ncsmac/mac/slot_clock.hpp"

#include <algorithm>
#include <cstddef>
#include <stdexcept>

namespace ncsmac::mac {

void SlotClock::on_beacon(TimeNs now, const Beacon& beacon) {
  if (beacon.slot_duration_us == 0) return;  // not a valid beacon (frame_problem rejects it)
  sync_time_ = now;
  sync_slot_ = beacon.slot_index;
  slot_duration_ns_ = static_cast<DurationNs>(beacon.slot_duration_us) * kMicrosecond;
  frame_length_slots_ = beacon.frame_length_slots;
  schedule_.assign(beacon.schedule.begin(), beacon.schedule.end());
}

void SlotClock::throw_unsynchronised() {
  throw std::logic_error("SlotClock::slot_start before the first beacon");
}

std::optional<std::uint64_t> SlotClock::next_slot(TimeNs now) const {
  if (!synchronised()) return std::nullopt;
  if (now <= sync_time_) return sync_slot_;
  const TimeNs elapsed = now - sync_time_;
  auto slots = static_cast<std::uint64_t>(elapsed / slot_duration_ns_);
  if (elapsed % slot_duration_ns_ != 0) ++slots;
  return sync_slot_ + slots;
}

std::uint64_t SlotClock::count_awaiting_beacon(std::uint64_t from, std::uint64_t to) const {
  if (frame_length_slots_ == 0 || to <= sync_slot_ + 1) return 0;
  from = std::max(from, sync_slot_ + 1);
  if (to <= from) return 0;
  // Frame starts after the synchronising slot are sync_slot_ + m·F, m ≥ 1: those below `to`
  // minus those below `from`.
  const auto below = [&](std::uint64_t slot) { return (slot - sync_slot_ - 1) / frame_length_slots_; };
  return below(to) - below(from);
}

std::optional<LoopId> SlotClock::scheduled_loop(std::uint64_t slot) const {
  if (schedule_.empty() || slot < sync_slot_ || slot - sync_slot_ >= schedule_.size()) {
    return std::nullopt;
  }
  return schedule_[static_cast<std::size_t>(slot - sync_slot_)];
}

std::optional<std::uint64_t> SlotClock::first_scheduled_slot(LoopId loop,
                                                           std::uint64_t from) const {
  if (from < sync_slot_) from = sync_slot_;
  if (from >= schedule_end()) return std::nullopt;
  const auto begin = schedule_.begin() + static_cast<std::ptrdiff_t>(from - sync_slot_);
  const auto found = std::find(begin, schedule_.end(), loop);
  if (found == schedule_.end()) return std::nullopt;
  return sync_slot_ + static_cast<std::uint64_t>(found - schedule_.begin());
}

}  // namespace ncsmac::mac
