// Slotted ALOHA at a node (paper, section "MAC Protocols", SA, after Roberts 1975; "AIRA" in
// Chen et al. 2020): when a slot begins, a node holding an update transmits it with the
// channel access probability p, or backs off with 1 − p. Mean AoI 1 / (p (1 − p)^(N−1))
// (paper eq. AoISA), minimal at p = 1/N.
//
// Slot timing comes from the GW's beacons only (SlotStartTimer: beacons to broadcast_address;
// a node that heard none never transmits; it counts on through lost beacons, and acts in a
// frame's first slot only after that frame's beacon). There is no
// ACK: a transmitted update leaves the buffer, the node cannot know whether it arrived. Under
// LCFS the plant hands over a new update every T_s (= one slot), so the buffer is nearly
// always full (paper: LCFS makes eq. AoISA hold, the node always sends the newest state).
//
// Coins drawn ahead: every slot that starts while the buffer holds an update draws one coin,
// and the buffer stays non-empty until the node sends. So once it holds an update, the node
// draws the coins of the coming slots, in slot order, until one succeeds, and sleeps until
// that slot (next_wakeup()) instead of waking at every slot start; while its buffer is empty
// it does not wake at all, and counts the slots that passed when it next hears from the plant
// or the GW. Same coins in the same slots as drawing one per slot start, from the node's own
// stream: the runtime only makes fewer calls (a simulator N fewer timer events per slot). At
// most kMaxCoinsAhead coins are drawn at once (p = 0, or a tiny p, never loops for long).
#pragma once

#include <cstdint>
#include <limits>
#include <optional>

#include "ncsmac/core/random_stream.hpp"
#include "ncsmac/mac/data_frame_sequencer.hpp"
#include "ncsmac/mac/node_mac.hpp"
#include "ncsmac/mac/time_contract.hpp"
#include "ncsmac/mac/slot_start_timer.hpp"
#include "ncsmac/mac/update_buffer.hpp"

namespace ncsmac::mac {

struct SlottedAlohaNodeConfig {
  // p, the probability of transmitting in a slot that finds an update in the buffer, 0..1.
  // Required: the default NaN is rejected, because the right value depends on N (paper:
  // p = 1/N, the age-optimal value; mac::ProtocolFactory decides it).
  double access_probability = std::numeric_limits<double>::quiet_NaN();
  QueueDiscipline queue_discipline = QueueDiscipline::lcfs;
};

class SlottedAlohaNode final : public NodeMac {
 public:
  // `loop` 1..max_loop_id and config.access_probability in [0, 1] (std::invalid_argument
  // otherwise). `random` is this node's own stream, e.g. (seed, mac_node, loop).
  SlottedAlohaNode(LoopId loop, SlottedAlohaNodeConfig config, RandomStream random);

  // Stores `update` (of this node's loop, std::invalid_argument otherwise); it waits for a
  // slot start. Into an empty buffer of a synchronised node it draws the coins ahead (and
  // returns true: the wakeup moved); otherwise it returns false.
  bool handle_update(TimeNs now, const Data& update, MacActions& out) override;
  // A beacon from the GW to broadcast_address re-synchronises the slot grid (order of events:
  // see SlotStartTimer; a beacon for a slot not acted on yet makes next_wakeup() == now).
  // Every other frame is ignored; one with a slot duration of 0 is rejected.
  void handle_frame(TimeNs now, const Frame& frame, MacActions& out) override;
  // At a slot start (now ≥ next_wakeup()): with an update in the buffer, uses the slot's coin,
  // bernoulli(p) from the stream (drawn ahead, or now), and on success transmits buffer.pop()
  // as one data frame (DataFrameSequencer); with an empty buffer it draws nothing. Slots that
  // passed without the node acting (a frame's first slot whose beacon did not come, see
  // SlotStartTimer; slots a late runtime let pass) spend their coins and send nothing: every
  // slot that starts with an update in the buffer spends one coin, however the node is woken.
  // An early call does nothing.
  void handle_timer(TimeNs now, MacActions& out) override;
  // With an update in the buffer: the start, on the beacon-learnt grid, of the slot whose coin
  // succeeded (or of the first slot whose coin is not drawn yet); nullopt before the first
  // beacon and while the buffer is empty.
  std::optional<TimeNs> next_wakeup() const override {
    if (buffer_.empty()) return std::nullopt;
    return slots_.next_wakeup();
  }

  LoopId loop() const override { return frames_.loop(); }

  // The coins drawn at once at most: the node wakes at the slot after them to draw on.
  static constexpr std::uint64_t kMaxCoinsAhead = 1024;

  // Counters since construction, for KPIs and tests, besides stats().
  // Coin flips drawn, those drawn ahead for slots still to come included.
  std::uint64_t slots_with_update() const { return slots_with_update_; }
  // Slots that started with an empty buffer, counted up to the node's last call.
  std::uint64_t slots_without_update() const { return slots_without_update_; }
  std::uint64_t slots_skipped() const { return slots_.slots_skipped(); }
  std::uint64_t slots_without_beacon() const { return slots_.slots_without_beacon(); }
  const UpdateBuffer& buffer() const { return buffer_; }
  const SlotClock& slot_clock() const { return slots_.clock(); }

 private:
  CallTimeCheck time_;  // now never decreases between calls (mac/time_contract.hpp)
  DataFrameSequencer frames_;
  double access_probability_;
  RandomStream random_;
  UpdateBuffer buffer_;
  // Counts the slots that started before `now` with the buffer empty (the node was not woken
  // for them) as passed.
  void pass_empty_slots(TimeNs now);
  // With an update in the buffer and no coin in hand: draws the coins of the slots from
  // slots_.next_slot() on until one succeeds (coin_ready_), or kMaxCoinsAhead failed, and
  // passes the failed slots.
  void draw_coins_ahead();
  void send(MacActions& out);
  // The coins of `passed` slots handed over without acting in them (the first one's drawn
  // ahead, if coin_ready_), with an update in the buffer: spent, nothing sent.
  void spend_coins_of_passed_slots(std::uint64_t passed);

  SlotStartTimer slots_;
  // The coin of slots_.next_slot() was drawn and succeeded; only while the buffer holds an
  // update (a send clears it).
  bool coin_ready_ = false;
  std::uint64_t slots_with_update_ = 0;
  std::uint64_t slots_without_update_ = 0;
};

}  // namespace ncsmac::mac
