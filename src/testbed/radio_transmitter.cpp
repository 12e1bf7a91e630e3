#include "ncsmac/testbed/radio_transmitter.hpp"

#include <algorithm>

#include "ncsmac/testbed/air_envelope.hpp"

namespace ncsmac::testbed {
namespace {

// The simulator's jitter streams: RandomStream(seed, timing, 1'000'000 + radio, repetition).
constexpr std::uint64_t kJitterStreamOffset = 1'000'000;

}  // namespace

RadioTransmitter::RadioTransmitter(asio::io_context& io, const TestbedSetup& setup,
                                   const TestbedClock& clock, UdpEndpoint& socket,
                                   std::uint16_t air_port, std::uint16_t radio,
                                   TimingSamples& lateness, SentHandler sent)
    : setup_(setup),
      airtimes_(setup),
      socket_(socket),
      air_port_(air_port),
      radio_(radio),
      sent_(std::move(sent)),
      jitter_(setup.seed, StreamPurpose::timing, kJitterStreamOffset + radio, setup.repetition),
      timer_(io, clock, lateness, [this](TimeNs now) { start(now); }) {}

void RadioTransmitter::transmit(TimeNs now, const mac::Frame& frame) {
  waiting_.push_back(Waiting{frame, 0});
  schedule(now);
}

// As the simulator's schedule_start: a frame waits processing_delay + U[0, jitter] from `now`
// and for the radio's previous frame to end.
void RadioTransmitter::schedule(TimeNs now) {
  if (timer_.armed() || waiting_.empty()) return;
  DurationNs delay = setup_.processing_delay;
  if (setup_.processing_jitter > 0) {
    delay += static_cast<DurationNs>(
        jitter_.below(static_cast<std::uint64_t>(setup_.processing_jitter) + 1));
  }
  waiting_.front().added_delay = delay;
  timer_.arm(std::max(now + delay, free_at_));
}

void RadioTransmitter::start(TimeNs now) {
  if (waiting_.empty()) return;
  const Waiting next = waiting_.front();
  waiting_.pop_front();
  AirEnvelope envelope;
  envelope.direction = AirDirection::to_air;
  envelope.radio = radio_;
  envelope.sequence = sequence_++;
  envelope.airtime_ns = airtimes_.of(next.frame);
  envelope.added_delay_ns = next.added_delay;
  envelope.frame = next.frame;
  socket_.send(air_port_, encode(envelope));
  ++frames_sent_;
  free_at_ = now + envelope.airtime_ns;
  if (sent_) sent_(now, next.frame);
  if (!waiting_.empty()) schedule(free_at_);
}

}  // namespace ncsmac::testbed
