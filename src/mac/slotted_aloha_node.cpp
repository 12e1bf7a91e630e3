#include "ncsmac/mac/slotted_aloha_node.hpp"

#include <stdexcept>
#include <string>
#include <utility>

namespace ncsmac::mac {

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

bool SlottedAlohaNode::handle_update(TimeNs now, const Data& update, MacActions& /*out*/) {
  time_.enter(now, "SlottedAlohaNode", loop(), "handle_update");
  frames_.check_loop(update);
  ++stats_.updates_received;
  const bool was_empty = buffer_.empty();
  stats_.updates_dropped += buffer_.push(update);
  if (!was_empty || !slots_.synchronised()) return false;  // the coins ahead stand
  pass_empty_slots(now);
  draw_coins_ahead();
  return true;
}

void SlottedAlohaNode::handle_frame(TimeNs now, const Frame& frame, MacActions& /*out*/) {
  time_.enter(now, "SlottedAlohaNode", loop(), "handle_frame");
  if (buffer_.empty()) pass_empty_slots(now);  // on the grid they started on
  const bool was_synchronised = slots_.synchronised();
  ++stats_.frames_received;
  if (!slots_.on_frame(now, frame)) {
    SlotStartTimer::count_unused(stats_, frame);
    return;
  }
  // The first beacon of a node that already holds an update: its coins, from that slot on.
  if (!was_synchronised && !buffer_.empty()) draw_coins_ahead();
}

void SlottedAlohaNode::handle_timer(TimeNs now, MacActions& out) {
  time_.enter(now, "SlottedAlohaNode", loop(), "handle_timer");
  const std::uint64_t due = slots_.next_slot();
  const std::optional<std::uint64_t> slot = slots_.take_slot(now);
  const std::uint64_t passed = (slot ? *slot : slots_.next_slot()) - due;
  spend_coins_of_passed_slots(passed);
  if (!slot) {
    // Passed up to a frame's first slot that awaits its beacon: its coin comes next.
    if (passed > 0 && !buffer_.empty()) draw_coins_ahead();
    return;
  }
  if (buffer_.empty()) {
    ++slots_without_update_;
    return;
  }
  if (!coin_ready_) {  // kMaxCoinsAhead failed before this slot, or a runtime woke every slot
    ++slots_with_update_;
    coin_ready_ = random_.bernoulli(access_probability_);
  }
  if (coin_ready_) {
    coin_ready_ = false;
    send(out);
  }
  if (!buffer_.empty()) draw_coins_ahead();  // FCFS: more updates wait
}

void SlottedAlohaNode::spend_coins_of_passed_slots(std::uint64_t passed) {
  if (passed == 0 || buffer_.empty()) return;
  if (coin_ready_) {  // drawn ahead for the first of them
    coin_ready_ = false;
    --passed;
  }
  slots_with_update_ += passed;
  for (; passed > 0; --passed) random_.bernoulli(access_probability_);
}

// A slot that starts at `now` itself is not passed: the runtime calls the node at a slot start
// after the plant's sample and the frames that end then.
void SlottedAlohaNode::pass_empty_slots(TimeNs now) {
  slots_without_update_ += slots_.pass_slots_started_before(now);
}

void SlottedAlohaNode::draw_coins_ahead() {
  const std::uint64_t failed =
      random_.failures_before_success(access_probability_, kMaxCoinsAhead);
  coin_ready_ = failed < kMaxCoinsAhead;
  slots_with_update_ += coin_ready_ ? failed + 1 : failed;
  slots_.pass_slots_before(slots_.next_slot() + failed);
}

void SlottedAlohaNode::send(MacActions& out) {
  frames_.send(buffer_.front(), out.transmit);
  ++stats_.data_frames_sent;
  buffer_.drop_front();
}

}  // namespace ncsmac::mac
