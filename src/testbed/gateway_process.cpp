#include "ncsmac/testbed/gateway_process.hpp"

#include <spdlog/spdlog.h>

#include "ncsmac/testbed/air_envelope.hpp"
#include "ncsmac/testbed/app_protocol.hpp"

namespace ncsmac::testbed {
namespace {

std::vector<std::unique_ptr<ErrorModel>> error_models_of(const TestbedSetup& setup) {
  std::vector<std::unique_ptr<ErrorModel>> models;
  for (const TestbedLoop& loop : setup.loops) {
    models.push_back(std::make_unique<ErrorModel>(loop.system.A(), loop.system.sigma()));
  }
  return models;
}

std::vector<const ErrorModel*> pointers(const std::vector<std::unique_ptr<ErrorModel>>& models) {
  std::vector<const ErrorModel*> out;
  for (const auto& model : models) out.push_back(model.get());
  return out;
}

}  // namespace

GatewayProcess::GatewayProcess(asio::io_context& io, const TestbedSetup& setup,
                               const TestbedClock& clock, const PortLayout& ports,
                               const asio::ip::address& address)
    : clock_(clock),
      ports_(ports),
      error_models_(error_models_of(setup)),
      factory_(setup.protocol, mac::MacNetwork{setup.loop_count(), setup.sample_period}),
      mac_(factory_.make_gateway(pointers(error_models_))),
      update_sequences_(setup.loop_count(), 0),
      poll_sent_(setup.loop_count()),
      socket_(io, address, ports.gateway(),
              [this](std::span<const std::uint8_t> d) { on_datagram(d); }),
      transmitter_(setup, socket_, ports.air(), 0,
                   [this](TimeNs start, const mac::Frame& frame) { on_sent(start, frame); }),
      timer_(io, clock, report_.timings[timing::timer_lateness],
             [this](TimeNs wanted) {
               const TimeNs now = machine_time_.at(wanted);
               mac_->handle_timer(now, actions_);
               after_call(now);
             }),
      starter_(io, clock, report_.timings[timing::timer_lateness], [this](TimeNs wanted) {
        const TimeNs now = machine_time_.at(wanted);
        mac_->start(now, actions_);
        after_call(now);
      }) {
  report_.role = "gateway";
  report_.timings[timing::poll_round_trip];
  for (const char* counter :
       {"frames_received", "updates_forwarded", "datagrams_rejected", "unknown_sources"}) {
    report_.counters[counter] = 0;
  }
  gaps_.count_into(report_.counters);
}

void GatewayProcess::start() {
  starter_.arm(0);
}

void GatewayProcess::on_datagram(std::span<const std::uint8_t> datagram) {
  const AirDecodeResult air = decode_air_envelope(datagram);
  const auto* envelope = std::get_if<AirEnvelope>(&air);
  if (envelope == nullptr || envelope->direction != AirDirection::from_air ||
      clock_.now() < 0 || starter_.armed()) {
    ++report_.counters["datagrams_rejected"];
    return;
  }
  const mac::Frame& frame = envelope->frame;
  // Delivered to another radio, or sent by no node of the run.
  if (envelope->radio != mac::gateway_address || frame.header.source == mac::gateway_address ||
      frame.header.source > update_sequences_.size()) {
    ++report_.counters["unknown_sources"];
    return;
  }
  // The air numbers its envelopes per receiver: one sequence for everything it sends here.
  const SequenceVerdict verdict = gaps_.observe(0, envelope->sequence);
  gaps_.count_into(report_.counters);
  if (!SequenceGaps::use(verdict)) return;
  ++report_.counters["frames_received"];
  // At the frame's end on the air, where a radio's receiver timestamps it.
  const TimeNs now = machine_time_.at(envelope->time_ns);
  if (const auto* data = std::get_if<mac::Data>(&frame.payload);
      data != nullptr && data->loop_id >= 1 && data->loop_id <= poll_sent_.size() &&
      frame.header.source == mac::node_address(data->loop_id)) {
    std::optional<TimeNs>& polled = poll_sent_[data->loop_id - 1];
    if (polled) {
      report_.timings[timing::poll_round_trip].add(clock_.real_ns(now - *polled));
      polled.reset();
    }
  }
  mac_->handle_frame(now, frame, actions_);
  after_call(now);
}

void GatewayProcess::on_sent(TimeNs start, const mac::Frame& frame) {
  if (const auto* poll = std::get_if<mac::Poll>(&frame.payload);
      poll != nullptr && poll->loop_id >= 1 && poll->loop_id <= poll_sent_.size()) {
    poll_sent_[poll->loop_id - 1] = start;
  }
}

void GatewayProcess::after_call(TimeNs now) {
  for (const mac::Frame& frame : actions_.transmit) transmitter_.transmit(now, frame);
  for (const mac::Data& update : actions_.deliver) {
    if (update.loop_id == mac::no_loop || update.loop_id > update_sequences_.size()) continue;
    AppMessage message;
    message.type = AppMessageType::update;
    message.loop_id = update.loop_id;
    message.sequence = update_sequences_[update.loop_id - 1]++;
    message.step = update.generation_step;
    message.sent_ns = now;
    message.values.assign(update.state.begin(), update.state.end());
    socket_.send(ports_.controller(update.loop_id), encode(message));
    ++report_.counters["updates_forwarded"];
  }
  actions_.clear();
  timer_.follow(mac_->next_wakeup());
}

ProcessReport GatewayProcess::report() const {
  ProcessReport report = report_;
  const mac::MacStats& stats = mac_->stats();
  report.counters["beacons_sent"] = stats.beacons_sent;
  report.counters["polls_sent"] = stats.polls_sent;
  report.counters["poll_round_trips"] = stats.poll_round_trips;
  report.counters["poll_timeouts"] = stats.poll_timeouts;
  report.counters["late_poll_answers"] = stats.late_poll_answers;
  report.counters["poll_round_trip_total_ns"] =
      static_cast<std::uint64_t>(stats.poll_round_trip_total_ns);
  report.counters["poll_round_trip_max_ns"] =
      static_cast<std::uint64_t>(stats.poll_round_trip_max_ns);
  report.counters["mac_frames_rejected"] = stats.frames_rejected;
  report.counters["air_frames_sent"] = transmitter_.frames_sent();
  return report;
}

}  // namespace ncsmac::testbed
