// The gateway side of a MAC protocol: beacons, polls and ACKs as the protocol needs, and the
// forwarding of every received status update to its loop's controller (MacActions::deliver).
// Sans-I/O, like NodeMac: the runtime calls start() once at the experiment's start, then
// handle_frame / handle_timer, re-reading next_wakeup() after each call. What the machine did
// (beacons, polls and their round trips, ACKs, frames it ignored or rejected) is counted in
// stats() (mac/mac_stats.hpp), for the runtime to read instead of watching the frames.
#pragma once

#include <optional>

#include "ncsmac/core/time.hpp"
#include "ncsmac/mac/mac_actions.hpp"
#include "ncsmac/mac/mac_stats.hpp"

namespace ncsmac::mac {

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
