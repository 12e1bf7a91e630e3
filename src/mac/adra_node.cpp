#include "ncsmac/mac/adra_node.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>

namespace ncsmac::mac {
namespace {

Step checked_threshold(int delta) {
  if (delta < 1) {
    throw std::invalid_argument("AdraNode: age_threshold_delta must be given, >= 1; got " +
                                std::to_string(delta));
  }
  return delta;
}

double checked_probability(double p) {
  if (!(p >= 0.0 && p <= 1.0)) {  // also rejects NaN, the "not given" default
    throw std::invalid_argument("AdraNode: access_probability must be given, in [0, 1]; got " +
                                std::to_string(p));
  }
  return p;
}

}  // namespace

AdraNode::AdraNode(LoopId loop, AdraNodeConfig config, RandomStream random)
    : frames_(loop),
      age_threshold_delta_(checked_threshold(config.age_threshold_delta)),
      access_probability_(checked_probability(config.access_probability)),
      random_(std::move(random)),
      after_plan_(random_),
      buffer_(config.queue_discipline),
      acknowledged_step_(0 - config.initial_age_offset_steps) {}


bool AdraNode::handle_update(TimeNs now, const Data& update, MacActions& /*out*/) {
  time_.enter(now, "AdraNode", loop(), "handle_update");
  frames_.check_loop(update);
  pass_slots(now);
  const bool could_send = may_send();
  ++stats_.updates_received;
  stats_.updates_dropped += buffer_.push(update);
  newest_step_ =
      newest_step_ ? std::max(*newest_step_, update.generation_step) : update.generation_step;
  // A newer update only raises Δ̂: a node that could send still can, and its wakeup stands.
  if (could_send || !may_send()) return false;
  plan_wakeup();
  return true;
}

void AdraNode::handle_frame(TimeNs now, const Frame& frame, MacActions& /*out*/) {
  time_.enter(now, "AdraNode", loop(), "handle_frame");
  pass_slots(now);
  ++stats_.frames_received;
  if (!slots_.on_frame(now, frame)) {
    const auto* ack = std::get_if<Ack>(&frame.payload);
    if (ack == nullptr || frame.header.source != gateway_address ||
        frame.header.destination != node_address(loop()) || ack->loop_id != loop()) {
      SlotStartTimer::count_unused(stats_, frame);
      return;
    }
    handle_ack(*ack);
  }
  plan_wakeup();  // a new grid, or a new ν_ack
}

void AdraNode::handle_ack(const Ack& ack) {
  if (!newest_step_ || ack.generation_step <= acknowledged_step_ ||
      ack.generation_step > *newest_step_) {
    ++acks_ignored_;
    ++stats_.frames_ignored;
    return;
  }
  ++stats_.acks_received;
  acknowledged_step_ = ack.generation_step;
  // The buffer holds updates in generation order (LCFS: one; FCFS: oldest first).
  while (!buffer_.empty() && buffer_.front().generation_step <= acknowledged_step_) {
    buffer_.drop_front();
  }
}

void AdraNode::look_ahead() {
  after_plan_ = random_;
  failures_ahead_ = after_plan_.failures_before_success(access_probability_, kMaxCoinsAhead);
  success_ahead_ = failures_ahead_ < kMaxCoinsAhead;
  planned_ = true;
}

bool AdraNode::next_coin() {
  if (!planned_) look_ahead();
  if (failures_ahead_ > 0) {
    --failures_ahead_;
    return false;
  }
  // The coin after the failures: the success drawn already, or (after kMaxCoinsAhead
  // failures) the next coin of the stream after them.
  random_ = after_plan_;
  planned_ = false;
  return success_ahead_ || random_.bernoulli(access_probability_);
}

void AdraNode::plan_wakeup() {
  wakeup_.reset();
  if (!slots_.synchronised() || !may_send()) return;
  if (!planned_) look_ahead();
  wakeup_ = slots_.wakeup_for(slots_.next_slot() + failures_ahead_);
}

void AdraNode::handle_timer(TimeNs now, MacActions& out) {
  time_.enter(now, "AdraNode", loop(), "handle_timer");
  // A late call acts on the slot that contains `now`, as SlottedAlohaNode does: only the slots
  // before it pass (else any lateness, even 1 ns, would pass the slot woken for, and the node
  // would never send). Woken on time, now is that slot's start.
  if (wakeup_ && now == *wakeup_) {
    pass_slots(now);
  } else {
    const std::optional<std::uint64_t> containing = slots_.clock().slot_at(now);
    pass_slots(containing ? slots_.clock().slot_start(*containing) : now);
  }
  const std::uint64_t due = slots_.next_slot();
  const std::optional<std::uint64_t> slot = slots_.take_slot(now);
  // Slots handed over unacted: a frame's first slot whose beacon did not come, or (late) more.
  spend_coins_of_passed_slots((slot ? *slot : slots_.next_slot()) - due);
  if (!slot) {
    // Early, or late with a call in between that passed the slot containing now (and took its
    // coin): the wakeup moves to the next slot whose coin succeeds, never stays in the past.
    plan_wakeup();
    return;
  }
  if (may_send()) {
    ++slots_eligible_;
    if (next_coin()) send(out);
  } else if (!buffer_.empty()) {
    ++slots_below_threshold_;
  }
  plan_wakeup();
}

void AdraNode::send(MacActions& out) {
  frames_.send(buffer_.front(), out.transmit);
  ++stats_.data_frames_sent;
}

}  // namespace ncsmac::mac
