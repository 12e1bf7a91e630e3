// The gateway side of a MAC protocol: beacons, polls and ACKs as the protocol needs, and the
// forwarding of every received status update to its loop's controller (MacActions::deliver).
// Sans-I/O, like NodeMac: the runtime calls start() once at the experiment's start, then
// handle_frame / handle_timer, re-reading next_wakeup() after each call. What the machine did
// (beacons, polls and their round trips, ACKs, frames it ignored or rejected) is counted in
// stats() (mac/mac_stats.hpp), for the runtime to read instead of watching the frames.
//
//
// Time contract, as for NodeMac (mac/node_mac.hpp, mac/time_contract.hpp): `now` never
// decreases between calls, start() included; an earlier `now` throws std::logic_error naming
// the gateway, the call and both times. Late and early handle_timer calls are allowed, and
// next_wakeup() keeps the rules NodeMac states.
#pragma once

#include <cstddef>
#include <optional>

#include "ncsmac/core/time.hpp"
#include "ncsmac/mac/mac_actions.hpp"
#include "ncsmac/mac/mac_stats.hpp"

namespace ncsmac::mac {

// Whether a gateway serving loops 1..loop_count takes `data`, the payload of `frame`: the frame
// is addressed to the gateway and comes from the node of the loop it names, one of 1..loop_count.
// Every gateway ignores any other data frame (a stranger's, one node speaking for another
// loop, a loop beyond the network): it delivers nothing and updates no estimate.
inline bool is_from_a_node_of(const Frame& frame, const Data& data, std::size_t loop_count) {
  return frame.header.destination == gateway_address && data.loop_id != no_loop &&
         data.loop_id <= loop_count && frame.header.source == node_address(data.loop_id);
}

class GatewayMac {
 public:
  virtual ~GatewayMac() = default;

  virtual void start(TimeNs now, MacActions& out) = 0;
  virtual void handle_frame(TimeNs now, const Frame& frame, MacActions& out) = 0;
  virtual void handle_timer(TimeNs now, MacActions& out) = 0;
  virtual std::optional<TimeNs> next_wakeup() const = 0;

  // Counters since construction; the machine keeps them, a runtime only reads them.
  const MacStats& stats() const { return stats_; }

 protected:
  MacStats stats_;
};

}  // namespace ncsmac::mac
