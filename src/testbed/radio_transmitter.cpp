#include "ncsmac/testbed/radio_transmitter.hpp"

#include <algorithm>

#include "ncsmac/testbed/air_envelope.hpp"

namespace ncsmac::testbed {
namespace {

// The simulator's jitter streams: RandomStream(seed, timing, 1'000'000 + radio, repetition).
constexpr std::uint64_t kJitterStreamOffset = 1'000'000;

}  // namespace

RadioTransmitter::RadioTransmitter(const TestbedSetup& setup, UdpEndpoint& socket,
                                   std::uint16_t air_port, std::uint16_t radio, SentHandler sent)
    : setup_(setup),
      airtimes_(setup),
      socket_(socket),
      air_port_(air_port),
      radio_(radio),
      sent_(std::move(sent)),
      jitter_(setup.seed, StreamPurpose::timing, kJitterStreamOffset + radio, setup.repetition) {}

void RadioTransmitter::transmit(TimeNs now, const mac::Frame& frame) {
  DurationNs delay = setup_.processing_delay;
  if (setup_.processing_jitter > 0) {
    delay += static_cast<DurationNs>(
        jitter_.below(static_cast<std::uint64_t>(setup_.processing_jitter) + 1));
  }
  // Behind a frame that has not started yet the delay runs from that frame's end.
  const TimeNs start = last_start_ > now ? free_at_ + delay : std::max(now + delay, free_at_);
  AirEnvelope envelope;
  envelope.direction = AirDirection::to_air;
  envelope.radio = radio_;
  envelope.sequence = sequence_++;
  envelope.airtime_ns = airtimes_.of(frame);
  envelope.added_delay_ns = start - now;
  envelope.time_ns = start;
  envelope.frame = frame;
  socket_.send(air_port_, encode(envelope));
  ++frames_sent_;
  last_start_ = start;
  free_at_ = start + envelope.airtime_ns;
  if (sent_) sent_(start, frame);
}

}  // namespace ncsmac::testbed
