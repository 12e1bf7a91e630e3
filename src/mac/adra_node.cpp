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
      buffer_(config.queue_discipline),
      acknowledged_step_(0 - config.initial_age_offset_steps) {}

std::optional<Step> AdraNode::estimated_age() const {
  if (!newest_step_) return std::nullopt;
  return (*newest_step_ + 1) - acknowledged_step_;
}

bool AdraNode::handle_update(TimeNs /*now*/, const Data& update, MacActions& /*out*/) {
  frames_.check_loop(update);
  buffer_.push(update);
  newest_step_ =
      newest_step_ ? std::max(*newest_step_, update.generation_step) : update.generation_step;
  return false;  // the wakeup is the next slot start; Δ̂ is judged there
}

void AdraNode::handle_frame(TimeNs now, const Frame& frame, MacActions& /*out*/) {
  if (slots_.on_frame(now, frame)) return;
  const auto* ack = std::get_if<Ack>(&frame.payload);
  if (ack == nullptr || frame.header.source != gateway_address ||
      frame.header.destination != node_address(loop()) || ack->loop_id != loop()) {
    return;
  }
  handle_ack(*ack);
}

void AdraNode::handle_ack(const Ack& ack) {
  if (!newest_step_ || ack.generation_step <= acknowledged_step_ ||
      ack.generation_step > *newest_step_) {
    ++acks_ignored_;
    return;
  }
  ++acks_accepted_;
  acknowledged_step_ = ack.generation_step;
  // The buffer holds updates in generation order (LCFS: one; FCFS: oldest first).
  while (!buffer_.empty() && buffer_.front().generation_step <= acknowledged_step_) buffer_.pop();
}

void AdraNode::handle_timer(TimeNs now, MacActions& out) {
  if (!slots_.take_slot(now) || buffer_.empty()) return;
  if (estimated_age().value() < age_threshold_delta_) {
    ++slots_below_threshold_;
    return;
  }
  ++slots_eligible_;
  if (random_.bernoulli(access_probability_)) send(out);
}

void AdraNode::send(MacActions& out) {
  out.transmit.push_back(frames_.next_frame(buffer_.front()));
}

}  // namespace ncsmac::mac
