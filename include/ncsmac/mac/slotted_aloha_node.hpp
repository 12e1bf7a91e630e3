// Slotted ALOHA at a node (paper, section "MAC Protocols", SA, after Roberts 1975; "AIRA" in
// Chen et al. 2020): when a slot begins, a node holding an update transmits it with the
// channel access probability p, or backs off with 1 − p. Mean AoI 1 / (p (1 − p)^(N−1))
// (paper eq. AoISA), minimal at p = 1/N.
//
// Slot timing comes from the GW's beacons only (SlotStartTimer: beacons to broadcast_address;
// a node that heard none never transmits; it counts on through lost beacons). There is no
// ACK: a transmitted update leaves the buffer, the node cannot know whether it arrived. Under
// LCFS the plant hands over a new update every T_s (= one slot), so the buffer is nearly
// always full (paper: LCFS makes eq. AoISA hold, the node always sends the newest state).
#pragma once

#include <cstdint>
#include <limits>
#include <optional>

#include "ncsmac/core/random_stream.hpp"
#include "ncsmac/mac/data_frame_sequencer.hpp"
#include "ncsmac/mac/node_mac.hpp"
#include "ncsmac/mac/slot_start_timer.hpp"
#include "ncsmac/mac/update_buffer.hpp"

namespace ncsmac::mac {

// The paper's (and Kaul & Yates') age-optimal access probability p* = 1/N for N ≥ 1 loops
// (std::invalid_argument for N < 1).
double age_optimal_access_probability(int loop_count);

struct SlottedAlohaNodeConfig {
  // p, the probability of transmitting in a slot that finds an update in the buffer, 0..1.
  // Required: the default NaN is rejected, because the right value depends on N (paper:
  // p = 1/N, see age_optimal_access_probability).
  double access_probability = std::numeric_limits<double>::quiet_NaN();
  QueueDiscipline queue_discipline = QueueDiscipline::lcfs;
};

class SlottedAlohaNode final : public NodeMac {
 public:
  // `loop` 1..max_loop_id and config.access_probability in [0, 1] (std::invalid_argument
  // otherwise). `random` is this node's own stream, e.g. (seed, mac_node, loop).
  SlottedAlohaNode(LoopId loop, SlottedAlohaNodeConfig config, RandomStream random);

  // Stores `update` (of this node's loop, std::invalid_argument otherwise); it waits for a
  // slot start.
  bool handle_update(TimeNs now, const Data& update, MacActions& out) override;
  // A beacon from the GW to broadcast_address re-synchronises the slot grid (order of events:
  // see SlotStartTimer; a beacon for a slot not acted on yet makes next_wakeup() == now).
  // Every other frame is ignored.
  void handle_frame(TimeNs now, const Frame& frame, MacActions& out) override;
  // At a slot start (now ≥ next_wakeup()): with an update in the buffer, draws one
  // bernoulli(p) from the stream and on success transmits buffer.pop() as one data frame
  // (DataFrameSequencer); with an empty buffer it draws nothing. An early call does nothing.
  void handle_timer(TimeNs now, MacActions& out) override;
  // The start of the next slot on the beacon-learnt grid; nullopt before the first beacon.
  std::optional<TimeNs> next_wakeup() const override { return slots_.next_wakeup(); }

  LoopId loop() const override { return frames_.loop(); }

  // Counters since construction, for KPIs and tests.
  std::uint64_t frames_sent() const { return frames_.frames_sent(); }
  std::uint64_t slots_with_update() const { return slots_with_update_; }  // coin flips drawn
  std::uint64_t slots_without_update() const { return slots_without_update_; }
  std::uint64_t slots_skipped() const { return slots_.slots_skipped(); }
  const UpdateBuffer& buffer() const { return buffer_; }
  const SlotClock& slot_clock() const { return slots_.clock(); }

 private:
  DataFrameSequencer frames_;
  double access_probability_;
  RandomStream random_;
  UpdateBuffer buffer_;
  // Out of line: handle_timer runs at every slot and sends in few of them.
  [[gnu::noinline]] void send(MacActions& out);

  SlotStartTimer slots_;
  std::uint64_t slots_with_update_ = 0;
  std::uint64_t slots_without_update_ = 0;
};

}  // namespace ncsmac::mac
