#include "ncsmac/mac/aloha_node.hpp"

namespace ncsmac::mac {

AlohaNode::AlohaNode(LoopId loop) : frames_(loop) {}

bool AlohaNode::handle_update(TimeNs now, const Data& update, MacActions& out) {
  time_.enter(now, "AlohaNode", loop(), "handle_update");
  frames_.check_loop(update);  // before add(): a wrong update leaves no frame behind
  frames_.fill(out.transmit.add(), update);
  return true;  // it transmitted
}

void AlohaNode::handle_frame(TimeNs now, const Frame& /*frame*/, MacActions& /*out*/) {
  time_.enter(now, "AlohaNode", loop(), "handle_frame");
}

void AlohaNode::handle_timer(TimeNs now, MacActions& /*out*/) {
  time_.enter(now, "AlohaNode", loop(), "handle_timer");
}

}  // namespace ncsmac::mac
