#include "gateway_driver.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "ncsmac/mac/wire_format.hpp"
#include "ncsmac/testbed/app_protocol.hpp"

namespace ncsmac::radio {
namespace {

std::unique_ptr<mac::GatewayMac> make_gateway(
    const MacBlockConfig& config, const std::vector<std::unique_ptr<ErrorModel>>& models) {
  const mac::ProtocolFactory factory(config.protocol, config.network);
  std::vector<const ErrorModel*> pointers;
  if (factory.needs_error_models() || !models.empty()) {
    if (models.size() != config.network.loop_count) {
      throw std::invalid_argument(fmt::format(
          "loop_classes: {} error models for {} loops; protocol {} ranks by the loops' error "
          "models, so every loop needs a class",
          models.size(), config.network.loop_count, config.protocol.name));
    }
    for (const auto& model : models) pointers.push_back(model.get());
  }
  return factory.make_gateway(std::move(pointers));
}

}  // namespace

GatewayDriver::GatewayDriver(const MacBlockConfig& config,
                             std::vector<std::unique_ptr<ErrorModel>> error_models)
    : error_models_(std::move(error_models)),
      mac_(make_gateway(config, error_models_)),
      update_sequences_(config.network.loop_count, 0) {}

std::optional<TimeNs> GatewayDriver::next_wakeup() const {
  if (!started_) return TimeNs{0};
  return mac_->next_wakeup();
}

void GatewayDriver::on_phy_frame(TimeNs now, std::span<const std::uint8_t> bytes,
                                 DriverOutput& out) {
  const mac::DecodeResult decoded = mac::decode(bytes);
  if (!decoded) {
    counters_.count_phy_rejected(decoded.error().code);
    return;
  }
  if (!started_ || now < 0) {
    ++counters_.inputs_before_start;
    return;
  }
  ++counters_.phy_received;
  mac_->handle_frame(now, decoded.frame(), actions_);
  carry_out(now, out);
}

void GatewayDriver::on_timer(TimeNs now, DriverOutput& out) {
  if (now < 0) return;
  if (!started_) {
    started_ = true;
    mac_->start(now, actions_);
  } else {
    mac_->handle_timer(now, actions_);
  }
  carry_out(now, out);
}

void GatewayDriver::carry_out(TimeNs now, DriverOutput& out) {
  for (const mac::Frame& frame : actions_.transmit) out.phy.push_back(mac::encode(frame));
  counters_.phy_sent += actions_.transmit.size();
  for (const mac::Data& update : actions_.deliver) {
    // Gateways deliver only their own loops' updates (mac::is_from_a_node_of).
    if (update.loop_id == mac::no_loop || update.loop_id > update_sequences_.size()) continue;
    testbed::AppMessage message;
    message.type = testbed::AppMessageType::update;
    message.loop_id = update.loop_id;
    message.sequence = update_sequences_[update.loop_id - 1]++;
    message.step = update.generation_step;
    message.sent_ns = now;
    message.values.assign(update.state.begin(), update.state.end());
    out.app.push_back(AppDatagram{update.loop_id, testbed::encode(message)});
    ++counters_.app_sent;
  }
  actions_.clear();
}

}  // namespace ncsmac::radio
