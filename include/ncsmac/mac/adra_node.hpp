// Age-dependent random access (ADRA) at a node (paper, section "MAC Protocols", ADRA, after
// Chen, Gu, Liew 2020): a slotted ALOHA node that may transmit only while its AoI is at least
// the threshold δ (paper eq. adrathreshold: p_i[t] = 0 if Δ_i[t] < δ, p if Δ_i[t] ≥ δ).
//
// The node cannot see the AoI at the controller, so it estimates it from the GW's ACKs and
// counts every unacknowledged update as lost (paper: "every unacknowledged packet is lost on
// the sensor-to-GW link"). With
//   ν_ack  the generation step of the newest acknowledged update (initially
//          0 − initial_age_offset_steps: the plant's known initial state is step 0),
//   s      the generation step of the newest update the plant handed over,
// the estimate at a slot start is Δ̂ = (s + 1) − ν_ack: the AoI the controller will have at the
// next sampling instant s + 1 if nothing more arrives (paper section "Age of Information":
// Δ[t] = t − ν(t) with ν(t) < t).
//
// Buffer rule: a transmitted update stays in the buffer, so that in a later slot, still
// unacknowledged and with Δ̂ ≥ δ, it is sent again; the node always sends the update at the
// buffer's front (LCFS: the newest update handed over, whether or not it was sent before;
// FCFS: the oldest unacknowledged one). An ACK for step ν removes every stored update
// generated at or before ν: the controller has it, or a newer one.
//
// Slot timing as in SlottedAlohaNode (SlotStartTimer: from beacons only; never transmits
// before the first beacon; counts on through lost beacons; acts in a frame's first slot only
// after its beacon). An ACK must reach the node before the next slot start to keep it from
// sending a redundant copy there.
//
// Wakeups: whether a slot draws a coin (an update held, Δ̂ ≥ δ) changes only when the node
// is called (an update, an ACK), and the stream is the node's own. So while it may send, the
// node asks to be woken only at the slot whose coin succeeds; at every call it first acts on
// the slots that started since its last call with the state they started in (counts them,
// and takes their coins, all failures). The coins come from a look ahead: the node draws the
// coins from its stream's position up to the next success once, keeps how many fail before
// it and the stream after it, and takes them from there one eligible slot at a time, however
// often its eligibility changes in between. The same coins in the same slots as a node woken
// at every slot start that draws one coin per eligible slot, bit for bit (a runtime that does
// wake it at every slot start gets exactly that); a simulator just sends N fewer timer
// events per slot, and draws each coin once.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>

#include "ncsmac/core/random_stream.hpp"
#include "ncsmac/core/step.hpp"
#include "ncsmac/mac/data_frame_sequencer.hpp"
#include "ncsmac/mac/node_mac.hpp"
#include "ncsmac/mac/time_contract.hpp"
#include "ncsmac/mac/slot_start_timer.hpp"
#include "ncsmac/mac/update_buffer.hpp"

namespace ncsmac::mac {

struct AdraNodeConfig {
  // δ, in sampling periods, ≥ 1. Required: the default 0 is rejected (the optimum depends on
  // N and p, paper eq. for the mean AoI of ADRA). Chen et al.'s threshold applies to the AoI at
  // a slot's start, s − ν_ack, one less than Δ̂: their δ* is age_threshold_delta = δ* + 1
  // (docs/random-access.md). δ = 1 or 2 make ADRA slotted ALOHA that re-sends until ACKed.
  int age_threshold_delta = 0;
  // p, the access probability of a node at or above the threshold, 0..1. Required: the
  // default NaN is rejected.
  double access_probability = std::numeric_limits<double>::quiet_NaN();
  QueueDiscipline queue_discipline = QueueDiscipline::lcfs;
  // How many steps older than a fresh start the node believes its loop to be: ν_ack starts at
  // −initial_age_offset_steps. Lets the runtime stagger the nodes' starting ages, so that not
  // every node crosses δ in the same slot (protocol notes). Any value; default 0.
  Step initial_age_offset_steps = 0;
};

class AdraNode final : public NodeMac {
 public:
  // `loop` 1..max_loop_id, δ ≥ 1, p in [0, 1] (std::invalid_argument otherwise). `random` is
  // this node's own stream, e.g. (seed, mac_node, loop).
  AdraNode(LoopId loop, AdraNodeConfig config, RandomStream random);

  // Stores `update` (of this node's loop, std::invalid_argument otherwise) and makes its
  // generation step s if it is the newest so far.
  bool handle_update(TimeNs now, const Data& update, MacActions& out) override;
  // A beacon from the GW to broadcast_address re-synchronises the slot grid (SlotStartTimer).
  // An ACK from the GW to node_address(loop) for this loop moves ν_ack forward if its
  // generation step is newer than ν_ack and not newer than s (anything else cannot be right
  // and is ignored). Every other frame is ignored.
  void handle_frame(TimeNs now, const Frame& frame, MacActions& out) override;
  // At a slot start (now ≥ next_wakeup()): with an update in the buffer and Δ̂ ≥ δ, draws one
  // bernoulli(p) and on success transmits the buffer's front as one data frame
  // (DataFrameSequencer), keeping it stored; otherwise draws nothing. A late call acts on the
  // slot that contains `now` (the slots before it pass, their coins taken). An early call
  // sends nothing and leaves next_wakeup() as it was.
  void handle_timer(TimeNs now, MacActions& out) override;
  // Only the slots that need a call (see "Wakeups" above): while the node may send, the start
  // of the slot whose coin will succeed (or of the first after kMaxCoinsAhead failures);
  // nullopt before the first beacon and while it may not send.
  std::optional<TimeNs> next_wakeup() const override { return wakeup_; }

  // The coins looked at ahead at most: the node wakes at the slot after them to look on.
  static constexpr std::uint64_t kMaxCoinsAhead = 1024;

  LoopId loop() const override { return frames_.loop(); }

  // Δ̂ = (s + 1) − ν_ack in sampling periods; nullopt before the first update.
  std::optional<Step> estimated_age() const {
    if (!newest_step_) return std::nullopt;
    return (*newest_step_ + 1) - acknowledged_step_;
  }
  // ν_ack, the generation step of the newest acknowledged update (or its initial value).
  Step acknowledged_step() const { return acknowledged_step_; }

  // Counters since construction, for KPIs and tests.
  // Slot counts up to the node's last call (slots it was not woken for are counted then).
  std::uint64_t slots_eligible() const { return slots_eligible_; }  // coin flips drawn
  std::uint64_t slots_below_threshold() const { return slots_below_threshold_; }
  // ACKs of this loop that were stale (also in stats().frames_ignored); those it accepted are
  // stats().acks_received.
  std::uint64_t acks_ignored() const { return acks_ignored_; }
  std::uint64_t slots_skipped() const { return slots_.slots_skipped(); }
  std::uint64_t slots_without_beacon() const { return slots_.slots_without_beacon(); }
  const UpdateBuffer& buffer() const { return buffer_; }
  const SlotClock& slot_clock() const { return slots_.clock(); }

 private:
  CallTimeCheck time_;  // now never decreases between calls (mac/time_contract.hpp)
  void handle_ack(const Ack& ack);
  // Whether a slot starting now would draw a coin: an update held, Δ̂ ≥ δ.
  bool may_send() const {
    return !buffer_.empty() && estimated_age().value() >= age_threshold_delta_;
  }
  // Acts on the slots that started before `now` without a call (the node was not woken for
  // them), with the state before this call: counts them and takes their coins, which all
  // fail (the wakeup was at the first that succeeds). Inline: every call starts with it. A
  // slot that starts at `now` itself is left to the call: the runtime calls the node at a
  // slot start after the frames that end and the plant's sample then, and the timer last.
  void pass_slots(TimeNs now) { spend_coins_of_passed_slots(slots_.pass_slots_started_before(now)); }
  // Counts `passed` slots the node did not act in, with its state as it is, and takes their
  // coins: failures, unless a runtime woke it late or a frame's first slot's beacon did not
  // come (a success then passes unused).
  void spend_coins_of_passed_slots(std::uint64_t passed) {
    if (passed == 0 || buffer_.empty()) return;
    if (!may_send()) {
      slots_below_threshold_ += passed;
      return;
    }
    slots_eligible_ += passed;
    // Failures, as the look ahead found (a runtime that woke the node late may have let a
    // success pass: the slot is gone, its coin is taken all the same).
    if (planned_ && passed <= failures_ahead_) {
      failures_ahead_ -= passed;
      return;
    }
    for (std::uint64_t k = 0; k < passed; ++k) next_coin();
  }
  // The next coin, from the look ahead (made when there is none).
  bool next_coin();
  void look_ahead();
  // The wakeup for the current state: with may_send(), the slot of the next successful coin.
  void plan_wakeup();

  DataFrameSequencer frames_;
  Step age_threshold_delta_;
  double access_probability_;
  RandomStream random_;  // the stream before the look ahead's coins, while planned_
  // The look ahead: from random_'s position, failures_ahead_ more failures, then a success
  // (success_ahead_) or, after kMaxCoinsAhead failures, a coin not drawn yet; after_plan_ is
  // the stream after them.
  bool planned_ = false;
  bool success_ahead_ = false;
  std::uint64_t failures_ahead_ = 0;
  RandomStream after_plan_;
  UpdateBuffer buffer_;
  // Out of line: a runtime that wakes the node at every slot start sends in few of them.
  [[gnu::noinline]] void send(MacActions& out);

  SlotStartTimer slots_;
  std::optional<Step> newest_step_;  // s
  Step acknowledged_step_;           // ν_ack
  std::optional<TimeNs> wakeup_;
  std::uint64_t slots_eligible_ = 0;
  std::uint64_t slots_below_threshold_ = 0;
  std::uint64_t acks_ignored_ = 0;
};

}  // namespace ncsmac::mac
