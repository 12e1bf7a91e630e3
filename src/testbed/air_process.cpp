#include "ncsmac/testbed/air_process.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>

#include "ncsmac/testbed/air_capture.hpp"
#include "ncsmac/testbed/air_envelope.hpp"

namespace ncsmac::testbed {

AirProcess::AirProcess(asio::io_context& io, const TestbedSetup& setup, const TestbedClock& clock,
                       const PortLayout& ports, const asio::ip::address& address,
                       const std::string& capture_path)
    : clock_(clock),
      ports_(ports),
      air_(setup),
      sequences_(setup.loop_count() + 1, 0),
      socket_(io, address, ports.air(),
              [this](std::span<const std::uint8_t> d) { on_datagram(d); }),
      timer_(io, clock, report_.timings[timing::timer_lateness],
             [this](TimeNs) { advance(clock_.now()); }) {
  if (!capture_path.empty()) capture_.emplace(capture_path, pcap_linktype_user0);
  report_.role = "air";
  for (const char* counter :
       {"frames_heard", "datagrams_rejected", "unknown_sources"}) {
    report_.counters[counter] = 0;
  }
  gaps_.count_into(report_.counters);
}

void AirProcess::on_datagram(std::span<const std::uint8_t> datagram) {
  const TimeNs now = clock_.now();
  const AirDecodeResult decoded = decode_air_envelope(datagram);
  const auto* envelope = std::get_if<AirEnvelope>(&decoded);
  if (envelope == nullptr || envelope->direction != AirDirection::to_air || now < 0) {
    ++report_.counters["datagrams_rejected"];
    return;
  }
  // A radio the run does not have, or a frame whose MAC source is not the radio that sent it.
  if (envelope->radio >= sequences_.size() || envelope->frame.header.source != envelope->radio) {
    ++report_.counters["unknown_sources"];
    return;
  }
  const SequenceVerdict verdict = gaps_.observe(envelope->radio, envelope->sequence);
  gaps_.count_into(report_.counters);
  if (!SequenceGaps::use(verdict)) return;
  ++report_.counters["frames_heard"];
  air_.hear(now, envelope->time_ns, envelope->radio, envelope->airtime_ns,
            envelope->added_delay_ns, envelope->frame);
  advance(now);
}

void AirProcess::advance(TimeNs now) {
  deliveries_.clear();
  records_.clear();
  air_.advance(now, deliveries_, capture_ ? &records_ : nullptr);
  for (const AirFrameRecord& record : records_)
    capture_->write(std::max<TimeNs>(record.start, 0), encode_capture(record));
  for (const AirDelivery& delivery : deliveries_) {
    AirEnvelope envelope;
    envelope.direction = AirDirection::from_air;
    envelope.radio = delivery.receiver;
    envelope.sequence = sequences_[delivery.receiver]++;
    envelope.airtime_ns = delivery.airtime;
    envelope.time_ns = delivery.end;
    envelope.frame = delivery.frame;
    socket_.send(ports_.radio_or_gateway(delivery.receiver), encode(envelope));
  }
  if (const std::optional<TimeNs> next = air_.next_event()) timer_.arm(*next);
}

ProcessReport AirProcess::report() const {
  ProcessReport report = report_;
  report.counters["transmissions"] = air_.transmissions();
  report.counters["clamped_starts"] = air_.clamped_starts();
  report.counters["late_starts"] = air_.late_starts();
  for (const mac::FrameType type :
       {mac::FrameType::beacon, mac::FrameType::poll, mac::FrameType::data, mac::FrameType::ack}) {
    for (std::size_t k = 1; k <= air_outcome_count; ++k) {
      const auto outcome = static_cast<AirOutcome>(k);
      report.counters[fmt::format("frames.{}.{}", mac::name(type), name(outcome))] =
          air_.frame_count(type, outcome);
    }
  }
  if (capture_) report.counters["captured_frames"] = capture_->records();
  TimingSamples& slot = report.timings[timing::slot_start_error];
  for (const std::int64_t error : air_.slot_start_errors().samples())
    slot.add(clock_.real_ns(error));
  TimingSamples& lateness = report.timings[timing::start_lateness];
  for (const std::int64_t late : air_.start_lateness().samples()) lateness.add(clock_.real_ns(late));
  for (std::size_t loop = 1; loop < sequences_.size(); ++loop) {
    const AirLoopCounters& c = air_.loop_counters(static_cast<mac::LoopId>(loop));
    const std::string prefix = "loop" + std::to_string(loop) + ".";
    report.counters[prefix + "transmissions"] = c.transmissions;
    report.counters[prefix + "deliveries"] = c.deliveries;
    report.counters[prefix + "collisions"] = c.collisions;
    report.counters[prefix + "link_losses"] = c.link_losses;
    report.counters[prefix + "half_duplex_losses"] = c.half_duplex_losses;
  }
  return report;
}

}  // namespace ncsmac::testbed
