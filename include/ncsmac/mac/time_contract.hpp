// The time contract between a runtime and a MAC machine (mac/node_mac.hpp,
// mac/gateway_mac.hpp): the `now` of a call is never earlier than the `now` of the machine's
// previous call. Equal times are fine (many events at one instant, or a clock that did not
// tick); a decreasing one is a broken runtime (a clock stepped back, two clocks mixed up), and
// a machine that went on would compute negative ages and slot counts. Each machine keeps one
// CallTimeCheck and enters it first in every entry point, so a broken runtime gets a
// std::logic_error at its own call, before the machine changed anything.
#pragma once

#include <cstdint>
#include <limits>

#include "ncsmac/core/time.hpp"

namespace ncsmac::mac {

class CallTimeCheck {
 public:
  // Accepts `now` if it is not before the previous call's; else throws std::logic_error
  // naming `machine`, its `loop` (0: the gateway), the entry point `call` and both times,
  // and keeps the previous time. One compare and one store: the simulator's hot path.
  void enter(TimeNs now, const char* machine, std::uint32_t loop, const char* call) {
    if (now < previous_) [[unlikely]] {
      throw_time_went_back(machine, loop, call, previous_, now);
    }
    previous_ = now;
  }

 private:
  [[noreturn]] static void throw_time_went_back(const char* machine, std::uint32_t loop,
                                                const char* call, TimeNs previous, TimeNs now);

  TimeNs previous_ = std::numeric_limits<TimeNs>::min();
};

}  // namespace ncsmac::mac
