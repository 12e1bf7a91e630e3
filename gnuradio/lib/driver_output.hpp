// What a MAC driver (node_driver.hpp, gateway_driver.hpp) hands its block after one call:
// encoded frames for the PHY and encoded application datagrams, in the order the machine asked
// for them. The block publishes them as PDUs and clears the lists (capacity kept).
#pragma once

#include <cstdint>
#include <vector>

#include "ncsmac/mac/frame.hpp"

namespace ncsmac::radio {

struct AppDatagram {
  mac::LoopId loop = mac::no_loop;  // the loop whose controller (gateway) it is for
  std::vector<std::uint8_t> bytes;  // one app message (docs/app-protocol.md)
};

struct DriverOutput {
  std::vector<std::vector<std::uint8_t>> phy;  // wire-format frames (docs/wire-format.md)
  std::vector<AppDatagram> app;

  void clear() {
    phy.clear();
    app.clear();
  }
  bool empty() const { return phy.empty() && app.empty(); }
};

}  // namespace ncsmac::radio
