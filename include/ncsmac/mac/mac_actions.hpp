// What a MAC state machine asks its runtime to do, filled in by every handle_* call
// (architecture: "sans-I/O" machines answer with actions; a runtime only moves bytes and time).
#pragma once

#include "ncsmac/mac/frame.hpp"
#include "ncsmac/mac/kept_list.hpp"

namespace ncsmac::mac {

struct MacActions {
  // Frames to put on the air, in this order, as soon as the radio can (the runtime adds its
  // processing delay and the airtime; a half-duplex radio sends them back to back).
  FrameList transmit;
  // Gateway only: status updates to forward to their loops' controllers.
  UpdateList deliver;

  void clear() {
    transmit.clear();
    deliver.clear();
  }
  bool empty() const { return transmit.empty() && deliver.empty(); }
};

}  // namespace ncsmac::mac
