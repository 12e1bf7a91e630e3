// The gateway machine (any registered protocol, made by mac::ProtocolFactory) behind the byte
// interfaces of a GNU Radio block, without GNU Radio, so that gtest can drive it. The machine
// starts at scenario time 0 (next_wakeup() is 0 until then; the first on_timer starts it),
// takes wire-format frames from the PHY (on_phy_frame) and its timers (on_timer), and what it
// delivers comes out as app-protocol update datagrams, one per delivered update, numbered per
// loop (DriverOutput::app), beside the encoded frames it sends (DriverOutput::phy). PDUs that
// are no valid frame, and frames before the start, are counted and change nothing.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "driver_output.hpp"
#include "mac_block_config.hpp"
#include "ncsmac/control/error_model.hpp"
#include "ncsmac/mac/gateway_mac.hpp"
#include "ncsmac/mac/mac_actions.hpp"
#include "radio_counters.hpp"

namespace ncsmac::radio {

class GatewayDriver {
 public:
  // error_models: one per loop (error_models_of); may be empty when the protocol's policy
  // needs none (ProtocolFactory::needs_error_models), else std::invalid_argument naming
  // "loop_classes".
  GatewayDriver(const MacBlockConfig& config,
                std::vector<std::unique_ptr<ErrorModel>> error_models);

  void on_phy_frame(TimeNs now, std::span<const std::uint8_t> bytes, DriverOutput& out);
  void on_timer(TimeNs now, DriverOutput& out);
  std::optional<TimeNs> next_wakeup() const;

  bool started() const { return started_; }
  const mac::MacStats& mac_stats() const { return mac_->stats(); }
  const RadioCounters& counters() const { return counters_; }

 private:
  void carry_out(TimeNs now, DriverOutput& out);

  std::vector<std::unique_ptr<ErrorModel>> error_models_;
  std::unique_ptr<mac::GatewayMac> mac_;
  mac::MacActions actions_;
  std::vector<std::uint32_t> update_sequences_;  // per loop, index loop − 1
  bool started_ = false;
  RadioCounters counters_;
};

}  // namespace ncsmac::radio
