#include "ncsmac/mac/frame.hpp"

#include <fmt/format.h>

namespace ncsmac::mac {

namespace {

bool is_loop_id(LoopId id) {
  return id != no_loop && id <= max_loop_id;
}

std::optional<std::string> loop_id_problem(const char* frame_type, LoopId id) {
  if (is_loop_id(id)) {
    return std::nullopt;
  }
  return fmt::format("{}.loop_id is {}, must be 1..{}", frame_type, id, max_loop_id);
}

std::optional<std::string> payload_problem(const Beacon& beacon) {
  if (beacon.frame_length_slots < 1 || beacon.frame_length_slots > max_frame_length_slots) {
    return fmt::format("beacon.frame_length_slots is {}, must be 1..{}", beacon.frame_length_slots,
                       max_frame_length_slots);
  }
  if (beacon.slot_duration_us < 1) {
    return std::string("beacon.slot_duration_us is 0, must be at least 1");
  }
  if (!beacon.schedule.empty() && beacon.schedule.size() != beacon.frame_length_slots) {
    return fmt::format("beacon.schedule has {} entries, must be empty or one per slot ({})",
                       beacon.schedule.size(), beacon.frame_length_slots);
  }
  for (std::size_t slot = 0; slot < beacon.schedule.size(); ++slot) {
    if (beacon.schedule[slot] > max_loop_id) {
      return fmt::format("beacon.schedule[{}] is {}, must be 0 (unassigned) or 1..{}", slot,
                         beacon.schedule[slot], max_loop_id);
    }
  }
  return std::nullopt;
}

std::optional<std::string> payload_problem(const Poll& poll) {
  return loop_id_problem("poll", poll.loop_id);
}

std::optional<std::string> payload_problem(const Data& data) {
  if (auto problem = loop_id_problem("data", data.loop_id)) {
    return problem;
  }
  if (data.state.size() < min_state_entries) {  // more than max_state_entries cannot be built
    return fmt::format("data.state has {} entries, must be {}..{}", data.state.size(),
                       min_state_entries, max_state_entries);
  }
  return std::nullopt;
}

std::optional<std::string> payload_problem(const Ack& ack) {
  return loop_id_problem("ack", ack.loop_id);
}

}  // namespace

const char* name(FrameType type) {
  switch (type) {
    case FrameType::beacon:
      return "beacon";
    case FrameType::poll:
      return "poll";
    case FrameType::data:
      return "data";
    case FrameType::ack:
      return "ack";
  }
  return "unknown";
}

std::optional<std::string> frame_problem(const Frame& frame) {
  if (frame.header.source == broadcast_address) {
    return std::string(
        "header.source is the broadcast address, which is only a destination");
  }
  return std::visit([](const auto& payload) { return payload_problem(payload); }, frame.payload);
}

}  // namespace ncsmac::mac
