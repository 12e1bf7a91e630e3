#include "ncsmac/mac/random_access_gateway.hpp"

#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>

namespace ncsmac::mac {
namespace {

RandomAccessGatewayConfig paper_config(LoopId loop_count, bool send_beacons, bool send_acks) {
  RandomAccessGatewayConfig config;
  config.loop_count = loop_count;
  config.send_beacons = send_beacons;
  config.send_acks = send_acks;
  return config;
}

const RandomAccessGatewayConfig& checked(const RandomAccessGatewayConfig& config) {
  const std::string who = "RandomAccessGateway: ";
  if (config.loop_count == no_loop || config.loop_count > max_loop_id) {
    throw std::invalid_argument(who + "loop_count " + std::to_string(config.loop_count) +
                                " is outside 1.." + std::to_string(max_loop_id));
  }
  if (config.frame_length_slots == 0 || config.frame_length_slots > max_frame_length_slots) {
    throw std::invalid_argument(who + "frame_length_slots " +
                                std::to_string(config.frame_length_slots) + " is outside 1.." +
                                std::to_string(max_frame_length_slots));
  }
  constexpr auto max_slot_us = std::numeric_limits<std::uint32_t>::max();
  if (config.slot_duration < kMicrosecond || config.slot_duration % kMicrosecond != 0 ||
      config.slot_duration / kMicrosecond > static_cast<DurationNs>(max_slot_us)) {
    throw std::invalid_argument(who + "slot_duration " + std::to_string(config.slot_duration) +
                                " ns is not a whole number of microseconds in 1.." +
                                std::to_string(max_slot_us) + " us");
  }
  return config;
}

}  // namespace

RandomAccessGatewayConfig aloha_gateway_config(LoopId loop_count) {
  return paper_config(loop_count, false, false);
}
RandomAccessGatewayConfig slotted_aloha_gateway_config(LoopId loop_count) {
  return paper_config(loop_count, true, false);
}
RandomAccessGatewayConfig adra_gateway_config(LoopId loop_count) {
  return paper_config(loop_count, true, true);
}

RandomAccessGateway::RandomAccessGateway(RandomAccessGatewayConfig config)
    : config_(checked(config)), data_received_(config_.loop_count, 0) {}

DurationNs RandomAccessGateway::frame_duration() const {
  return static_cast<DurationNs>(config_.frame_length_slots) * config_.slot_duration;
}

void RandomAccessGateway::start(TimeNs now, MacActions& out) {
  time_.enter(now, "RandomAccessGateway", 0, "start");
  if (start_time_) throw std::logic_error("RandomAccessGateway::start called twice");
  start_time_ = now;
  if (config_.send_beacons) send_beacon(0, out);
}

std::optional<TimeNs> RandomAccessGateway::next_wakeup() const {
  if (!config_.send_beacons || !start_time_) return std::nullopt;
  return *start_time_ + static_cast<DurationNs>(next_frame_index_) * frame_duration();
}

void RandomAccessGateway::handle_timer(TimeNs now, MacActions& out) {
  time_.enter(now, "RandomAccessGateway", 0, "handle_timer");
  const auto due = next_wakeup();
  if (!due || now < *due) return;
  send_beacon(static_cast<std::uint64_t>((now - *start_time_) / frame_duration()), out);
}

void RandomAccessGateway::send_beacon(std::uint64_t frame_index, MacActions& out) {
  Beacon& beacon = std::get<Beacon>(
      out.transmit.emplace_back(next_header(broadcast_address), Beacon{}).payload);
  beacon.frame_length_slots = config_.frame_length_slots;
  beacon.slot_duration_us = static_cast<std::uint32_t>(config_.slot_duration / kMicrosecond);
  beacon.slot_index = frame_index * config_.frame_length_slots;
  next_frame_index_ = frame_index + 1;
  ++stats_.beacons_sent;
}

void RandomAccessGateway::handle_frame(TimeNs now, const Frame& frame, MacActions& out) {
  time_.enter(now, "RandomAccessGateway", 0, "handle_frame");
  ++stats_.frames_received;
  const auto* data = std::get_if<Data>(&frame.payload);
  if (data == nullptr || frame.header.destination != gateway_address) {
    ++stats_.frames_ignored;
    return;
  }
  if (!is_from_a_node_of(frame, *data, config_.loop_count)) {
    ++stats_.frames_rejected;  // an unknown source
    return;
  }
  ++data_received_[data->loop_id - 1U];
  ++data_received_total_;
  out.deliver.push_back(*data);
  if (!config_.send_acks) return;
  out.transmit.emplace_back(next_header(node_address(data->loop_id)),
                            Ack{data->loop_id, data->update_sequence, data->generation_step});
  ++stats_.acks_sent;
}

std::uint64_t RandomAccessGateway::data_received(LoopId loop) const {
  if (loop == no_loop || loop > config_.loop_count) return 0;
  return data_received_[loop - 1U];
}

MacHeader RandomAccessGateway::next_header(NodeAddress destination) {
  const MacHeader header{next_sequence_, gateway_address, destination};
  ++next_sequence_;  // unsigned: wraps at 2^16 as the header field does
  return header;
}

}  // namespace ncsmac::mac
