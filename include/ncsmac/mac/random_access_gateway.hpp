// The gateway of the random-access protocols (paper, section "MAC Protocols", contention-based
// protocols; subsection "Synchronization"):
//   ALOHA  forwards every status update it receives; sends nothing.
//   SA     also broadcasts a beacon at the start of every frame of slots (paper: 20 slots of
//          10 ms), from which the nodes learn the slot grid; the schedule stays empty.
//   ADRA   also acknowledges every received update, so that its node can estimate its AoI.
// The GW decides nothing; every node decides by itself when to send.
//
// Frames the GW sends are numbered by one counter (header.sequence 0, 1, ... over beacons and
// ACKs together, wrapping at 2^16), with source gateway_address.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "ncsmac/core/time.hpp"
#include "ncsmac/mac/gateway_mac.hpp"
#include "ncsmac/mac/time_contract.hpp"

namespace ncsmac::mac {

struct RandomAccessGatewayConfig {
  // Loops are 1..loop_count; a data frame of any other loop is rejected. Required (≥ 1, at
  // most max_loop_id): the default 0 is rejected.
  LoopId loop_count = 0;
  bool send_beacons = true;  // SA, ADRA: true; ALOHA: false
  // Slots per beacon frame, 1..max_frame_length_slots (paper: 20).
  std::uint16_t frame_length_slots = 20;
  // One slot (paper: T_s = 10 ms); a whole number of microseconds ≥ 1 µs that fits the
  // beacon's 32-bit slot_duration_us.
  DurationNs slot_duration = 10 * kMillisecond;
  bool send_acks = false;  // ADRA: true
};

// The paper's three gateways for `loop_count` loops, 20 slots of 10 ms per frame.
RandomAccessGatewayConfig aloha_gateway_config(LoopId loop_count);
RandomAccessGatewayConfig slotted_aloha_gateway_config(LoopId loop_count);
RandomAccessGatewayConfig adra_gateway_config(LoopId loop_count);

class RandomAccessGateway final : public GatewayMac {
 public:
  // std::invalid_argument for a config outside the ranges above.
  explicit RandomAccessGateway(RandomAccessGatewayConfig config);

  // Once, at the experiment's start (std::logic_error on a second call). With beacons: sends
  // the beacon of slot 0 at `now`; the beacon of frame k (slot index k·frame_length_slots) is
  // due at now + k·frame_length_slots·slot_duration.
  void start(TimeNs now, MacActions& out) override;
  // A data frame with destination gateway_address, a loop id 1..loop_count and source
  // node_address(loop id) is delivered (out.deliver) and, with send_acks, answered by an ACK
  // {loop_id, acked_update_sequence = update_sequence, generation_step} to
  // node_address(loop id), in that call. Duplicates are delivered and acknowledged again: the
  // GW does not filter, the controller keeps the freshest. A data frame to the GW of another
  // loop id or source is rejected (stats().frames_rejected), every other frame is ignored
  // (stats().frames_ignored). Works before start() too.
  void handle_frame(TimeNs now, const Frame& frame, MacActions& out) override;
  // With beacons, at now ≥ next_wakeup(): sends the beacon of the frame that contains `now`
  // (frames whose start the runtime let pass without a call get no beacon, and the grid does
  // not drift: beacon times stay start + k·frame duration). An early call does nothing.
  void handle_timer(TimeNs now, MacActions& out) override;
  // The next beacon's time; nullopt without beacons or before start().
  std::optional<TimeNs> next_wakeup() const override;

  const RandomAccessGatewayConfig& config() const { return config_; }
  DurationNs frame_duration() const;

  // Counters since construction, for KPIs, besides stats().
  // Data frames of loop `loop` (1..loop_count) received and delivered; 0 for other loops.
  std::uint64_t data_received(LoopId loop) const;
  std::uint64_t data_received_total() const { return data_received_total_; }

 private:
  CallTimeCheck time_;  // now never decreases between calls (mac/time_contract.hpp)
  void send_beacon(std::uint64_t frame_index, MacActions& out);
  MacHeader next_header(NodeAddress destination);

  RandomAccessGatewayConfig config_;
  std::optional<TimeNs> start_time_;
  std::uint64_t next_frame_index_ = 0;  // of the next beacon due
  std::uint16_t next_sequence_ = 0;
  std::vector<std::uint64_t> data_received_;  // index loop − 1
  std::uint64_t data_received_total_ = 0;
};

}  // namespace ncsmac::mac
