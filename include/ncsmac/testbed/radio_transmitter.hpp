// The sending half of a radio (a node's or the gateway's), as the simulator's radio sends: a
// frame the MAC asks for at `now` goes on the air after the scenario's processing delay +
// U[0, jitter] (drawn from the simulator's stream for that radio and repetition), once the
// radio is free: frames go one at a time, back to back, each for its airtime, and a frame
// queued behind another waits its own delay after that one's end. The radio hands the frame
// to the air at once, as a timed transmission (an air envelope with the start time on the
// shared clock, as an SDR is given a burst with its tx_time): the processing delay is the lead
// time in which the host's own delays go unseen.
#pragma once

#include <cstdint>
#include <functional>

#include "ncsmac/core/random_stream.hpp"
#include "ncsmac/mac/frame.hpp"
#include "ncsmac/testbed/airtime_model.hpp"
#include "ncsmac/testbed/testbed_setup.hpp"
#include "ncsmac/testbed/udp_endpoint.hpp"

namespace ncsmac::testbed {

class RadioTransmitter {
 public:
  // `sent` is told of each frame as it goes on the air (the gateway times its polls).
  using SentHandler = std::function<void(TimeNs start, const mac::Frame& frame)>;

  RadioTransmitter(const TestbedSetup& setup, UdpEndpoint& socket, std::uint16_t air_port,
                   std::uint16_t radio, SentHandler sent = {});

  // The MAC asked for `frame` at scenario time `now` (never decreasing between calls).
  void transmit(TimeNs now, const mac::Frame& frame);

  std::uint64_t frames_sent() const { return frames_sent_; }

 private:
  const TestbedSetup& setup_;
  AirtimeModel airtimes_;
  UdpEndpoint& socket_;
  std::uint16_t air_port_;
  std::uint16_t radio_;
  SentHandler sent_;
  RandomStream jitter_;
  TimeNs last_start_ = 0;  // of the last frame handed to the air
  TimeNs free_at_ = 0;     // when that frame ends
  std::uint32_t sequence_ = 0;
  std::uint64_t frames_sent_ = 0;
};

}  // namespace ncsmac::testbed
