// The sending half of a radio (a node's or the gateway's), as the simulator's radio sends: a
// frame the MAC asks for goes on the air after the scenario's processing delay + U[0, jitter]
// (drawn from the simulator's stream for that radio and repetition), once the radio is free:
// frames go one at a time, back to back, each for its airtime. Going on the air is sending
// the frame in an air envelope to the air's port.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>

#include "ncsmac/core/random_stream.hpp"
#include "ncsmac/mac/frame.hpp"
#include "ncsmac/testbed/airtime_model.hpp"
#include "ncsmac/testbed/real_time_timer.hpp"
#include "ncsmac/testbed/testbed_setup.hpp"
#include "ncsmac/testbed/udp_endpoint.hpp"

namespace ncsmac::testbed {

class RadioTransmitter {
 public:
  // `sent` is told of each frame as it goes on the air (the gateway times its polls).
  using SentHandler = std::function<void(TimeNs start, const mac::Frame& frame)>;

  RadioTransmitter(asio::io_context& io, const TestbedSetup& setup, const TestbedClock& clock,
                   UdpEndpoint& socket, std::uint16_t air_port, std::uint16_t radio,
                   TimingSamples& lateness, SentHandler sent = {});

  void transmit(TimeNs now, const mac::Frame& frame);

  std::uint64_t frames_sent() const { return frames_sent_; }

 private:
  struct Waiting {
    mac::Frame frame;
    DurationNs added_delay;
  };
  void schedule(TimeNs now);
  void start(TimeNs now);

  const TestbedSetup& setup_;
  AirtimeModel airtimes_;
  UdpEndpoint& socket_;
  std::uint16_t air_port_;
  std::uint16_t radio_;
  SentHandler sent_;
  RandomStream jitter_;
  std::deque<Waiting> waiting_;
  TimeNs free_at_ = 0;
  std::uint32_t sequence_ = 0;
  std::uint64_t frames_sent_ = 0;
  RealTimeTimer timer_;
};

}  // namespace ncsmac::testbed
