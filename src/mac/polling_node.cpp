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
  // The per-sample case, a scalar loop's update over the scalar one held: assign_data's copy
  // without a stack frame (the first update, or a state of another size, goes to hold()).
  // It returns false: a polling node never has a wakeup and answers polls only.
  if (scalar_held_ && update.state.size() == 1) {
    Data& held = *newest_;
    held.loop_id = update.loop_id;
    held.update_sequence = update.update_sequence;
    held.generation_step = update.generation_step;
    held.state[0] = update.state[0];
    return false;
  }
  hold(update);
  return false;
}

void PollingNode::hold(const Data& update) {
  if (newest_) {
    assign_data(*newest_, update);  // reuses the held state's storage
  } else {
    newest_ = update;
  }
  scalar_held_ = newest_->state.size() == 1;
}

void PollingNode::handle_frame(TimeNs now, const Frame& frame, MacActions& out) {
  time_.enter(now, "PollingNode", loop_, "handle_frame");
  const auto* poll = std::get_if<Poll>(&frame.payload);
  if (poll == nullptr || poll->loop_id != loop_ || frame.header.source != gateway_address) return;
  if (frame.header.destination != node_address(loop_) &&
      frame.header.destination != broadcast_address) {
    return;
  }
  if (!newest_) return;
  Frame& answer = out.transmit.add();
  answer.header = MacHeader{next_sequence_++, node_address(loop_), gateway_address};
  assign_payload(answer, *newest_);
  if (last_sent_) {
    assign_data(*last_sent_, *newest_);  // reuses the last sent state's storage
  } else {
    last_sent_ = newest_;
  }
  ++data_frames_sent_;
}

void PollingNode::handle_timer(TimeNs now, MacActions&) {
  time_.enter(now, "PollingNode", loop_, "handle_timer");
}

}  // namespace ncsmac::mac
