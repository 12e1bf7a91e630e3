#include "ncsmac/mac/slotted_aloha_node.hpp"

#include <stdexcept>
#include <string>
#include <utility>

namespace ncsmac::mac {

double age_optimal_access_probability(int loop_count) {
  if (loop_count < 1) {
    throw std::invalid_argument(
        "age_optimal_access_probability: N = " + std::to_string(loop_count) + ", need N >= 1");
  }
  return 1.0 / static_cast<double>(loop_count);
}

namespace {

double checked_probability(double p) {
  if (!(p >= 0.0 && p <= 1.0)) {  // also rejects NaN, the "not given" default
    throw std::invalid_argument(
        "SlottedAlohaNode: access_probability must be given, in [0, 1]; got " + std::to_string(p));
  }
  return p;
}

}  // namespace

SlottedAlohaNode::SlottedAlohaNode(LoopId loop, SlottedAlohaNodeConfig config, RandomStream random)
    : frames_(loop),
      access_probability_(checked_probability(config.access_probability)),
      random_(std::move(random)),
      buffer_(config.queue_discipline) {}

bool SlottedAlohaNode::handle_update(TimeNs /*now*/, const Data& update, MacActions& /*out*/) {
  frames_.check_loop(update);
  buffer_.push(update);
  return false;  // the wakeup is the next slot start whatever the buffer holds
}

void SlottedAlohaNode::handle_frame(TimeNs now, const Frame& frame, MacActions& /*out*/) {
  slots_.on_frame(now, frame);
}

void SlottedAlohaNode::handle_timer(TimeNs now, MacActions& out) {
  if (!slots_.take_slot(now)) return;
  if (buffer_.empty()) {
    ++slots_without_update_;
    return;
  }
  ++slots_with_update_;
  if (random_.bernoulli(access_probability_)) send(out);
}

void SlottedAlohaNode::send(MacActions& out) {
  out.transmit.push_back(frames_.next_frame(buffer_.pop()));
}

}  // namespace ncsmac::mac
