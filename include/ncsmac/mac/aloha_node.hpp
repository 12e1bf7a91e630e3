// Pure ALOHA at a node (paper, section "MAC Protocols", ALOHA, after Abramson 1970): every
// status update the plant hands over goes on the air at once as one data frame. No slots, no
// carrier sense, no ACK, no retransmission; the node ignores every frame it hears and never
// needs a timer.
#pragma once

#include <cstdint>
#include <optional>

#include "ncsmac/mac/data_frame_sequencer.hpp"
#include "ncsmac/mac/node_mac.hpp"
#include "ncsmac/mac/time_contract.hpp"

namespace ncsmac::mac {

class AlohaNode final : public NodeMac {
 public:
  // `loop` 1..max_loop_id (std::invalid_argument otherwise); the node's address is
  // node_address(loop).
  explicit AlohaNode(LoopId loop);

  // Transmits `update` in the same call: one data frame numbered and addressed as
  // DataFrameSequencer says. No transmit buffer: an update never waits, so a queue discipline
  // (LCFS or FCFS) would change nothing. `update.loop_id` must be this node's loop
  // (std::invalid_argument otherwise).
  bool handle_update(TimeNs now, const Data& update, MacActions& out) override;
  // Ignores every frame (counted in stats().frames_ignored): pure ALOHA listens to nothing.
  void handle_frame(TimeNs now, const Frame& frame, MacActions& out) override;
  void handle_timer(TimeNs now, MacActions& out) override;
  // Always nullopt.
  std::optional<TimeNs> next_wakeup() const override { return std::nullopt; }

  LoopId loop() const override { return frames_.loop(); }

 private:
  CallTimeCheck time_;  // now never decreases between calls (mac/time_contract.hpp)
  DataFrameSequencer frames_;
};

}  // namespace ncsmac::mac
