// Loop i's node machine (any registered protocol, made by mac::ProtocolFactory) behind the
// byte interfaces of a GNU Radio block, with no GNU Radio in it, so that gtest can drive it:
//   on_app_datagram  a sample from the plant (the testbed's app protocol) → handle_update
//   on_phy_frame     a wire-format frame the PHY decoded → handle_frame
//   on_timer         when now ≥ next_wakeup() → handle_timer
// Frames the machine asks for come out encoded in DriverOutput::phy. Anything that is not a
// sample of this loop, or not one valid frame, is counted in counters() and changes nothing.
// Times are scenario ns since the experiment's start and must not decrease between calls
// (mac/time_contract.hpp); calls before time 0 are dropped and counted.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>

#include "driver_output.hpp"
#include "mac_block_config.hpp"
#include "ncsmac/mac/mac_actions.hpp"
#include "ncsmac/mac/node_mac.hpp"
#include "radio_counters.hpp"

namespace ncsmac::radio {

class NodeDriver {
 public:
  // The machine's random stream is the simulator's and the testbed's: (seed, mac_node, loop,
  // repetition). std::invalid_argument naming "loop" for a loop outside 1..N.
  NodeDriver(const MacBlockConfig& config, int loop);

  void on_app_datagram(TimeNs now, std::span<const std::uint8_t> bytes, DriverOutput& out);
  void on_phy_frame(TimeNs now, std::span<const std::uint8_t> bytes, DriverOutput& out);
  void on_timer(TimeNs now, DriverOutput& out);
  std::optional<TimeNs> next_wakeup() const { return mac_->next_wakeup(); }

  mac::LoopId loop() const { return loop_; }
  const mac::MacStats& mac_stats() const { return mac_->stats(); }
  const RadioCounters& counters() const { return counters_; }

 private:
  void carry_out(DriverOutput& out);

  mac::LoopId loop_;
  std::unique_ptr<mac::NodeMac> mac_;
  mac::MacActions actions_;
  std::uint32_t update_sequence_ = 0;
  RadioCounters counters_;
};

}  // namespace ncsmac::radio
