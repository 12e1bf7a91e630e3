#include "ncsmac/mac/beacon_schedule_gateway.hpp"

#include <stdexcept>
#include <string>
#include <utility>

#include "ncsmac/mac/frame_schedule.hpp"
#include "ncsmac/mac/gateway_loop_views.hpp"

namespace ncsmac::mac {

namespace {

void check(bool ok, const std::string& problem) {
  if (!ok) throw std::invalid_argument("BeaconScheduleGateway: " + problem);
}

}  // namespace

BeaconScheduleGateway::BeaconScheduleGateway(BeaconScheduleGatewayConfig config,
                                             std::size_t loop_count,
                                             std::vector<const ErrorModel*> error_models)
    : config_(std::move(config)),
      loop_count_(loop_count),
      error_models_(std::move(error_models)),
      ages_(config_.loop_sample_periods.empty()
                ? GatewayAgeTracker(loop_count, config_.sample_period)
                : GatewayAgeTracker(config_.loop_sample_periods)),
      reliability_(loop_count, config_.reliability_window) {
  check(ages_.loop_count() == loop_count,
        "give one sampling period per loop in loop_sample_periods, or none");
  check(loop_count >= 1 && loop_count <= max_loop_id,
        "loop_count must be in 1..max_loop_id, got " + std::to_string(loop_count));
  check(config_.frame_length_slots >= 1 && config_.frame_length_slots <= max_frame_length_slots,
        "frame_length_slots must be in 1.." + std::to_string(max_frame_length_slots));
  check(config_.slot_duration >= kMicrosecond && config_.slot_duration % kMicrosecond == 0,
        "slot_duration must be a whole number of microseconds >= 1 us");
  check(config_.slot_duration / kMicrosecond <= 0xFFFF'FFFF, "slot_duration must fit a u32 in us");
  check(error_models_.empty() || error_models_.size() == loop_count,
        "give one error model per loop or none");
  check(config_.policy != nullptr, "a scheduling policy is required");
  if (config_.policy->needs_error_models()) {
    check_error_models(error_models_, loop_count, config_.policy->ranking(),
                       "BeaconScheduleGateway");
  }
  for (std::size_t i = 1; i <= loop_count_; ++i) {
    loop_ids_.push_back(LoopView{static_cast<LoopId>(i)});
  }
  if (const std::optional<RankingPolicy> ranking = config_.policy->ranking();
      ranking && loop_count_ >= grouped_min_loops) {
    index_ = std::make_unique<GroupedRankingIndex>(*ranking, ages_, error_models_);
  }
}

void BeaconScheduleGateway::start(TimeNs now, MacActions& out) {
  time_.enter(now, "BeaconScheduleGateway", 0, "start");
  started_ = true;
  frame_start_ = now;
  frame_index_ = 0;
  send_beacon(now, out);
}

void BeaconScheduleGateway::handle_timer(TimeNs now, MacActions& out) {
  time_.enter(now, "BeaconScheduleGateway", 0, "handle_timer");
  if (!started_ || now < frame_start_ + frame_duration()) return;
  const auto frames_ahead = static_cast<std::uint64_t>((now - frame_start_) / frame_duration());
  frame_index_ += frames_ahead;
  frame_start_ += static_cast<DurationNs>(frames_ahead) * frame_duration();
  send_beacon(now, out);
}

std::optional<TimeNs> BeaconScheduleGateway::next_wakeup() const {
  if (!started_) return std::nullopt;
  return frame_start_ + frame_duration();
}

bool BeaconScheduleGateway::schedule_with_index(TimeNs now) {
  index_->refresh_reliability(now, reliability_);
  if (!index_->beats_scan()) return false;
  std::optional<Schedule> schedule =
      greedy_schedule(*index_, config_.frame_length_slots, now, config_.sample_period);
  if (!schedule) return false;
  schedule_ = *schedule;
  return true;
}

void BeaconScheduleGateway::send_beacon(TimeNs now, MacActions& out) {
  const std::uint64_t first_slot = current_frame_first_slot();
  if (index_ && schedule_with_index(now)) {
    ++grouped_schedules_;
  } else if (config_.policy->reads_views()) {
    schedule_ = greedy_schedule(gateway_loop_views(now, ages_, reliability_, error_models_),
                                config_.frame_length_slots, *config_.policy, now, first_slot, ages_,
                                config_.sample_period);
  } else {
    schedule_ =
        greedy_schedule(loop_ids_, config_.frame_length_slots, *config_.policy, now, first_slot);
  }
  for (LoopId loop : schedule_) {
    if (loop == no_loop) continue;
    reliability_.on_poll_sent(now, loop);
    if (index_) index_->reliability_changed(loop);
  }

  Beacon& beacon = std::get<Beacon>(
      out.transmit
          .emplace_back(MacHeader{next_sequence_++, gateway_address, broadcast_address}, Beacon{})
          .payload);
  beacon.frame_length_slots = config_.frame_length_slots;
  beacon.slot_duration_us = static_cast<std::uint32_t>(config_.slot_duration / kMicrosecond);
  beacon.slot_index = first_slot;
  beacon.schedule = schedule_;
  ++stats_.beacons_sent;
  config_.policy->on_schedule_broadcast(now, first_slot, schedule_);
}

void BeaconScheduleGateway::handle_frame(TimeNs now, const Frame& frame, MacActions& out) {
  time_.enter(now, "BeaconScheduleGateway", 0, "handle_frame");
  ++stats_.frames_received;
  const auto* data = std::get_if<Data>(&frame.payload);
  if (data == nullptr || frame.header.destination != gateway_address) {
    ++stats_.frames_ignored;
    return;
  }
  if (!is_from_a_node_of(frame, *data, loop_count_)) {
    ++stats_.frames_rejected;  // an unknown source
    return;
  }
  out.deliver.push_back(*data);
  if (ages_.on_data(now, data->loop_id, data->generation_step) && index_) {
    index_->set_arrival(data->loop_id, now);
  }
  reliability_.on_data_received(now, data->loop_id);
  if (index_) index_->reliability_changed(data->loop_id);
  config_.policy->on_update_delivered(now, data->loop_id);
}

}  // namespace ncsmac::mac
