// The time a testbed process hands its MAC machine. Each call acts for an instant that the
// call's source names (a timer its wanted time, a frame from the air the end the air stamped
// on it, an application datagram its arrival), as an SDR's MAC acts on hardware timestamps;
// events reach the process slightly out of that order (a frame that ended before a timer's
// instant may be read after the timer fired), so the instant handed on is the latest seen so
// far, which keeps the machines' time contract (mac/node_mac.hpp: now never decreases).
#pragma once

#include <algorithm>

#include "ncsmac/core/time.hpp"

namespace ncsmac::testbed {

class MachineTime {
 public:
  // The instant to call the machine with for an event at `instant`.
  TimeNs at(TimeNs instant) {
    latest_ = std::max(latest_, instant);
    return latest_;
  }
  TimeNs latest() const { return latest_; }

 private:
  TimeNs latest_ = 0;
};

}  // namespace ncsmac::testbed
