#include "ncsmac/mac/polling_node.hpp"

#include <stdexcept>
#include <string>

namespace ncsmac::mac {

PollingNode::PollingNode(LoopId loop) : loop_(loop) {
  if (loop == no_loop || loop > max_loop_id) {
    throw std::invalid_argument("PollingNode: loop must be in 1..max_loop_id, got " +
                                std::to_string(loop));
  }
}

bool PollingNode::handle_update(TimeNs now, const Data& update, MacActions&) {
  time_.enter(now, "PollingNode", loop_, "handle_update");
  ++stats_.updates_received;
  stats_.updates_dropped += newest_unsent_ ? 1 : 0;  // replaced before any poll asked for it
  newest_unsent_ = true;
  newest_ = update;
  return false;  // a polling node never has a wakeup and answers polls only
}

std::uint32_t PollingNode::handle_updates(TimeNs first, DurationNs period, std::uint32_t count,
                                          Data& update, MacActions&) {
  if (count == 0) return 0;
  time_.enter(first, "PollingNode", loop_, "handle_update");
  // Each sample but the last is replaced by the next one before any poll could ask for it.
  const std::uint32_t replaced = count - 1;
  update.update_sequence += replaced;
  update.generation_step += replaced;
  time_.enter(first + static_cast<DurationNs>(replaced) * period, "PollingNode", loop_, "handle_update");
  stats_.updates_received += count;
  stats_.updates_dropped += replaced + (newest_unsent_ ? 1 : 0);
  newest_unsent_ = true;
  newest_ = update;
  return count;
}

void PollingNode::handle_frame(TimeNs now, const Frame& frame, MacActions& out) {
  time_.enter(now, "PollingNode", loop_, "handle_frame");
  ++stats_.frames_received;
  const auto* poll = std::get_if<Poll>(&frame.payload);
  if (poll == nullptr || poll->loop_id != loop_ ||
      (frame.header.destination != node_address(loop_) &&
       frame.header.destination != broadcast_address)) {
    ++stats_.frames_ignored;
    return;
  }
  if (frame.header.source != gateway_address) {
    ++stats_.frames_rejected;  // a poll of this loop from an unknown source
    return;
  }
  if (!newest_) return;
  out.transmit.emplace_back(MacHeader{next_sequence_++, node_address(loop_), gateway_address},
                            *newest_);
  last_sent_ = newest_;
  newest_unsent_ = false;
  ++stats_.data_frames_sent;
}

void PollingNode::handle_timer(TimeNs now, MacActions&) {
  time_.enter(now, "PollingNode", loop_, "handle_timer");
}

}  // namespace ncsmac::mac
