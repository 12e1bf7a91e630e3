// What one MAC machine did since its construction, counted by the machine itself so that every
// runtime (simulator, UDP testbed, GNU Radio blocks) reads the same numbers through
// NodeMac::stats() and GatewayMac::stats() instead of watching frames go by. A machine counts
// only what applies to it; the other fields stay 0 (a node sends no polls, a gateway receives
// no updates from a plant).
//
// Every frame handed to handle_frame counts once in frames_received and, if the machine has no
// use for it, once more in frames_ignored or frames_rejected:
//   ignored   well-formed, but not for this machine (another destination, a frame type it does
//             not use, a stale ACK);
//   rejected  breaking the frame limits of mac/frame.hpp (frame_problem) in a field the
//             machine reads, or from an unknown source: a data frame at the GW whose loop id is
//             0 or greater than N, or whose source is not that loop's node. Rejected frames
//             change nothing, and a GW does not deliver them.
//
// Poll round trips (WiFresh, pMEF) are measured by the GW from the `now` of the call that sent
// the poll to the `now` of the call that handed it the answer. An answer from a loop whose
// poll already timed out is late: counted in late_poll_answers, not as a round trip, and it
// starts no poll (the timeout already did). Frames carry no poll number, so when the GW polls
// the same loop again after a timeout, that loop's next answer counts for the new poll.
#pragma once

#include <cstdint>

#include "ncsmac/core/time.hpp"

namespace ncsmac::mac {

struct MacStats {
  // Status updates from the plant (node: handle_update calls), and those the transmit buffer
  // dropped unsent: replaced by a newer one (LCFS) or pushed out of a full queue (FCFS). ADRA
  // keeps a sent update until it is acknowledged, so its count includes sent ones replaced
  // before their ACK. First, with data_frames_sent: the fields a node touches per sample.
  std::uint64_t updates_received = 0;
  std::uint64_t updates_dropped = 0;

  // Frames sent (put into MacActions::transmit).
  std::uint64_t data_frames_sent = 0;  // node: status updates sent, repeats included
  std::uint64_t beacons_sent = 0;      // GW: SA, ADRA, RR, MEF
  std::uint64_t polls_sent = 0;        // GW: WiFresh, pMEF
  std::uint64_t acks_sent = 0;         // GW: ADRA

  // Polls (GW of WiFresh and pMEF).
  std::uint64_t poll_timeouts = 0;          // polls given up after poll_timeout without an answer
  std::uint64_t poll_round_trips = 0;       // polls answered in time by a data frame
  DurationNs poll_round_trip_total_ns = 0;  // sum of those round trips, ns
  DurationNs poll_round_trip_max_ns = 0;    // longest of them, ns; 0 without round trips
  std::uint64_t late_poll_answers = 0;      // answers after their poll timed out

  // Frames received (handle_frame calls), and those of no use to the machine.
  std::uint64_t frames_received = 0;
  std::uint64_t frames_ignored = 0;
  std::uint64_t frames_rejected = 0;
  std::uint64_t acks_received = 0;  // node: ACKs of its loop that moved its ν_ack (ADRA)

  // The mean poll round trip in ns, 0 without round trips.
  double mean_poll_round_trip_ns() const {
    return poll_round_trips == 0 ? 0.0
                                 : static_cast<double>(poll_round_trip_total_ns) /
                                       static_cast<double>(poll_round_trips);
  }

  friend bool operator==(const MacStats&, const MacStats&) = default;
};

}  // namespace ncsmac::mac
