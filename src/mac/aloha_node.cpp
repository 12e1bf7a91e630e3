#include "ncsmac/mac/aloha_node.hpp"

namespace ncsmac::mac {

AlohaNode::AlohaNode(LoopId loop, AlohaNodeConfig config)
    : frames_(loop), buffer_(config.queue_discipline) {}

bool AlohaNode::handle_update(TimeNs /*now*/, const Data& update, MacActions& out) {
  frames_.check_loop(update);
  buffer_.push(update);
  while (!buffer_.empty()) {
    frames_.fill(out.transmit.add(), buffer_.front());
    buffer_.drop_front();
  }
  return true;  // it transmitted
}

void AlohaNode::handle_frame(TimeNs /*now*/, const Frame& /*frame*/, MacActions& /*out*/) {}

void AlohaNode::handle_timer(TimeNs /*now*/, MacActions& /*out*/) {}

}  // namespace ncsmac::mac
