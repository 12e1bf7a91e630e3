#include "ncsmac/testbed/node_radio_process.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "ncsmac/core/random_stream.hpp"
#include "ncsmac/testbed/air_envelope.hpp"
#include "ncsmac/testbed/app_protocol.hpp"

namespace ncsmac::testbed {
namespace {

// SequenceGaps keys: app messages by type, air envelopes by sending radio above them.
constexpr std::uint64_t kAirKeyOffset = 1 << 8;

}  // namespace

NodeRadioProcess::NodeRadioProcess(asio::io_context& io, const TestbedSetup& setup,
                                   const TestbedClock& clock, const PortLayout& ports,
                                   const asio::ip::address& address, mac::LoopId loop)
    : setup_(setup),
      clock_(clock),
      loop_(loop),
      factory_(setup.protocol, mac::MacNetwork{setup.loop_count(), setup.sample_period}),
      // The simulator's node stream: (seed, mac_node, loop, repetition).
      mac_(factory_.make_node(
          loop, RandomStream(setup.seed, StreamPurpose::mac_node, loop, setup.repetition))),
      socket_(io, address, ports.radio(loop),
              [this](std::span<const std::uint8_t> d) { on_datagram(d); }),
      transmitter_(setup, socket_, ports.air(), static_cast<std::uint16_t>(loop)),
      timer_(io, clock, report_.timings[timing::timer_lateness], [this](TimeNs wanted) {
        const TimeNs now = machine_time_.at(wanted);
        mac_->handle_timer(now, actions_);
        after_call(now);
      }) {
  report_.role = "radio";
  report_.loop = loop;
  for (const char* counter :
       {"samples", "frames_received", "datagrams_rejected", "unknown_sources"}) {
    report_.counters[counter] = 0;
  }
  gaps_.count_into(report_.counters);
  after_call(machine_time_.at(std::max<TimeNs>(clock_.now(), 0)));
}

void NodeRadioProcess::on_datagram(std::span<const std::uint8_t> datagram) {
  const TimeNs arrival = clock_.now();
  if (arrival < 0) return;  // before the epoch nothing runs (the machines start at time 0)
  if (const AppDecodeResult app = decode_app_message(datagram);
      const auto* sample = std::get_if<AppMessage>(&app)) {
    // A plant samples step t at its instant t (≤ now / T_s + its phase): a step outside
    // [0, now / T_s + 1] is not from this loop's plant.
    if (sample->type != AppMessageType::sample || sample->loop_id != loop_ || sample->step < 0 ||
        sample->step > arrival / setup_.sample_period + 1) {
      ++report_.counters["datagrams_rejected"];
      return;
    }
    const SequenceVerdict verdict =
        gaps_.observe(static_cast<std::uint64_t>(sample->type), sample->sequence);
    gaps_.count_into(report_.counters);
    if (!SequenceGaps::use(verdict)) return;
    ++report_.counters["samples"];
    mac::Data update;
    update.loop_id = loop_;
    update.update_sequence = update_sequence_++;
    update.generation_step = sample->step;
    update.state.assign(sample->values.begin(), sample->values.end());
    // false: the wakeup is unchanged and nothing was asked (mac/node_mac.hpp).
    // At its sampling instant, where the plant's sample is timestamped.
    const TimeNs now = machine_time_.at(sampling_instant(setup_, loop_, sample->step));
    if (mac_->handle_update(now, update, actions_)) after_call(now);
  } else if (const AirDecodeResult air = decode_air_envelope(datagram);
             const auto* envelope = std::get_if<AirEnvelope>(&air)) {
    if (envelope->direction != AirDirection::from_air) {
      ++report_.counters["datagrams_rejected"];
      return;
    }
    // Delivered to another radio, or not from the gateway (nodes hear only its frames).
    if (envelope->radio != loop_ || envelope->frame.header.source != mac::gateway_address) {
      ++report_.counters["unknown_sources"];
      return;
    }
    const SequenceVerdict verdict = gaps_.observe(kAirKeyOffset, envelope->sequence);
    gaps_.count_into(report_.counters);
    if (!SequenceGaps::use(verdict)) return;
    ++report_.counters["frames_received"];
    // At the frame's end on the air, where a radio's receiver timestamps it.
    const TimeNs now = machine_time_.at(envelope->time_ns);
    mac_->handle_frame(now, envelope->frame, actions_);
    after_call(now);
  } else {
    ++report_.counters["datagrams_rejected"];
  }
}

void NodeRadioProcess::after_call(TimeNs now) {
  for (const mac::Frame& frame : actions_.transmit) transmitter_.transmit(now, frame);
  actions_.clear();
  timer_.follow(mac_->next_wakeup());
}

ProcessReport NodeRadioProcess::report() const {
  ProcessReport report = report_;
  const mac::MacStats& stats = mac_->stats();
  report.counters["mac_data_frames_sent"] = stats.data_frames_sent;
  report.counters["mac_frames_rejected"] = stats.frames_rejected;
  report.counters["air_frames_sent"] = transmitter_.frames_sent();
  return report;
}

}  // namespace ncsmac::testbed
