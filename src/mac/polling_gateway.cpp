#include "ncsmac/mac/polling_gateway.hpp"

#include <stdexcept>
#include <string>
#include <utility>

#include "ncsmac/mac/gateway_loop_views.hpp"

namespace ncsmac::mac {

namespace {

void check(bool ok, const std::string& problem) {
  if (!ok) throw std::invalid_argument("PollingGateway: " + problem);
}

}  // namespace

PollingGateway::PollingGateway(PollingGatewayConfig config, std::size_t loop_count,
                               DurationNs sample_period,
                               std::vector<const ErrorModel*> error_models)
    : config_(config),
      loop_count_(loop_count),
      error_models_(std::move(error_models)),
      ages_(loop_count, sample_period),
      reliability_(loop_count, config.reliability_window) {
  check(loop_count >= 1 && loop_count <= max_loop_id,
        "loop_count must be in 1..max_loop_id, got " + std::to_string(loop_count));
  check(config_.poll_timeout > 0, "poll_timeout must be > 0 ns");
  check(error_models_.empty() || error_models_.size() == loop_count,
        "give one error model per loop or none");
  if (config_.policy.metric != RankingMetric::age) {
    check(error_models_.size() == loop_count, "the mse and nmse metrics need error models");
    for (const ErrorModel* model : error_models_) {
      check(model != nullptr, "the mse and nmse metrics need an error model for every loop");
    }
  }
}

std::vector<LoopView> PollingGateway::loop_views(TimeNs now) const {
  return gateway_loop_views(now, ages_, reliability_, error_models_);
}

void PollingGateway::poll_next(TimeNs now, MacActions& out) {
  polled_loop_ = select(loop_views(now), config_.policy);
  poll_time_ = now;
  reliability_.on_poll_sent(now, polled_loop_);
  out.transmit.push_back(
      Frame{MacHeader{next_sequence_++, gateway_address, node_address(polled_loop_)},
            Poll{polled_loop_}});
  ++polls_sent_;
}

void PollingGateway::start(TimeNs now, MacActions& out) {
  started_ = true;
  poll_next(now, out);
}

void PollingGateway::handle_frame(TimeNs now, const Frame& frame, MacActions& out) {
  const auto* data = std::get_if<Data>(&frame.payload);
  if (data == nullptr || frame.header.destination != gateway_address) return;
  out.deliver.push_back(*data);
  if (data->loop_id == no_loop || data->loop_id > loop_count_) return;
  ages_.on_data(now, data->loop_id, data->generation_step);
  if (!started_ || data->loop_id != polled_loop_) return;
  reliability_.on_data_received(now, data->loop_id);
  poll_next(now, out);
}

void PollingGateway::handle_timer(TimeNs now, MacActions& out) {
  if (!started_ || now < poll_time_ + config_.poll_timeout) return;
  ++timeouts_;
  poll_next(now, out);
}

std::optional<TimeNs> PollingGateway::next_wakeup() const {
  if (!started_) return std::nullopt;
  return poll_time_ + config_.poll_timeout;
}

}  // namespace ncsmac::mac
