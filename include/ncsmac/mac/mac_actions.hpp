// What a MAC state machine asks its runtime to do, filled in by every handle_* call
// (architecture: "sans-I/O" machines answer with actions; a runtime only moves bytes and time).
#pragma once

#include <vector>

#include "ncsmac/mac/frame.hpp"

namespace ncsmac::mac {

// Frames and updates hold their state inline (frame.hpp), so a runtime that keeps one
// MacActions and clears it after carrying it out fills it again without allocating: clear()
// keeps the lists' capacity.
struct MacActions {
  // Frames to put on the air, in this order, as soon as the radio can (the runtime adds its
  // processing delay and the airtime; a half-duplex radio sends them back to back).
  std::vector<Frame> transmit;
  // Gateway only: status updates to forward to their loops' controllers.
  std::vector<Data> deliver;

  void clear() {
    transmit.clear();
    deliver.clear();
  }
  bool empty() const { return transmit.empty() && deliver.empty(); }
};

}  // namespace ncsmac::mac
