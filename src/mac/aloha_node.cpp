#include "ncsmac/mac/aloha_node.hpp"

namespace ncsmac::mac {

AlohaNode::AlohaNode(LoopId loop) : frames_(loop) {}

bool AlohaNode::handle_update(TimeNs now, const Data& update, MacActions& out) {
  time_.enter(now, "AlohaNode", loop(), "handle_update");
  ++stats_.updates_received;
  frames_.send(update, out.transmit);
  ++stats_.data_frames_sent;
  return true;  // it transmitted
}

void AlohaNode::handle_frame(TimeNs now, const Frame& /*frame*/, MacActions& /*out*/) {
  time_.enter(now, "AlohaNode", loop(), "handle_frame");
  ++stats_.frames_received;
  ++stats_.frames_ignored;
}

void AlohaNode::handle_timer(TimeNs now, MacActions& /*out*/) {
  time_.enter(now, "AlohaNode", loop(), "handle_timer");
}

}  // namespace ncsmac::mac
