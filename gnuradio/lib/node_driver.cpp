#include "node_driver.hpp"

#include <fmt/format.h>

#include <stdexcept>
#include <variant>

#include "ncsmac/core/random_stream.hpp"
#include "ncsmac/mac/wire_format.hpp"
#include "ncsmac/testbed/app_protocol.hpp"

namespace ncsmac::radio {
namespace {

mac::LoopId checked_loop(const MacBlockConfig& config, int loop) {
  if (loop < 1 || static_cast<std::size_t>(loop) > config.network.loop_count) {
    throw std::invalid_argument(
        fmt::format("loop: {}; allowed: 1..{} (loop_count)", loop, config.network.loop_count));
  }
  return static_cast<mac::LoopId>(loop);
}

}  // namespace

NodeDriver::NodeDriver(const MacBlockConfig& config, int loop)
    : loop_(checked_loop(config, loop)),
      mac_(mac::ProtocolFactory(config.protocol, config.network)
               .make_node(loop_, RandomStream(config.seed, StreamPurpose::mac_node, loop_,
                                              config.repetition))) {}

void NodeDriver::on_app_datagram(TimeNs now, std::span<const std::uint8_t> bytes,
                                 DriverOutput& out) {
  const testbed::AppDecodeResult decoded = testbed::decode_app_message(bytes);
  const auto* sample = std::get_if<testbed::AppMessage>(&decoded);
  if (sample == nullptr || sample->type != testbed::AppMessageType::sample ||
      sample->loop_id != loop_) {
    ++counters_.app_rejected;
    return;
  }
  if (now < 0) {
    ++counters_.inputs_before_start;
    return;
  }
  ++counters_.app_received;
  mac::Data update;
  update.loop_id = loop_;
  update.update_sequence = update_sequence_++;
  update.generation_step = sample->step;
  update.state.assign(sample->values.begin(), sample->values.end());
  // false: nothing asked and the wakeup unchanged (mac/node_mac.hpp).
  if (mac_->handle_update(now, update, actions_)) carry_out(out);
}

void NodeDriver::on_phy_frame(TimeNs now, std::span<const std::uint8_t> bytes, DriverOutput& out) {
  const mac::DecodeResult decoded = mac::decode(bytes);
  if (!decoded) {
    counters_.count_phy_rejected(decoded.error().code);
    return;
  }
  if (now < 0) {
    ++counters_.inputs_before_start;
    return;
  }
  ++counters_.phy_received;
  mac_->handle_frame(now, decoded.frame(), actions_);
  carry_out(out);
}

void NodeDriver::on_timer(TimeNs now, DriverOutput& out) {
  if (now < 0) return;
  mac_->handle_timer(now, actions_);
  carry_out(out);
}

void NodeDriver::carry_out(DriverOutput& out) {
  for (const mac::Frame& frame : actions_.transmit) out.phy.push_back(mac::encode(frame));
  counters_.phy_sent += actions_.transmit.size();
  actions_.clear();
}

}  // namespace ncsmac::radio
