// gateway_mac: the gateway MAC machine of any registered protocol (mac::ProtocolFactory), as a
// message-only GNU Radio block (docs/radios.md). The machine starts at scenario time 0.
//   phy_in   PDUs of one wire-format frame each, as the PHY decoded them (docs/wire-format.md)
//   phy_out  PDUs of the frames the machine sends (beacons, polls, ACKs), metadata {radio: 0}
//   app_out  PDUs of the testbed's app protocol: one update per delivered status update, for
//            the loop's controller, metadata {loop: i} (docs/app-protocol.md)
//   stats    as node_mac's: MacStats, the ports' counters and the timer lateness
// Timers on a thread of the block, serialised with the handlers by one mutex; malformed PDUs
// are counted and change nothing.
#pragma once

#include <gnuradio/block.h>
#include <gnuradio/ncsmac/api.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace gr::ncsmac {

class NCSMAC_API gateway_mac : virtual public gr::block {
 public:
  using sptr = std::shared_ptr<gateway_mac>;

  // As node_mac::make, and loop_classes: a built-in loop class (easy, mid, hard, pendulum,
  // pendulum_physical) per loop or one for all, whose error models MEF and pMEF rank by;
  // may be empty for protocols that need none.
  static sptr make(const std::string& protocol, const std::string& options, int loop_count,
                   const std::vector<std::string>& loop_classes, double sample_period_ms = 10.0,
                   std::uint64_t seed = 1, std::uint64_t repetition = 0,
                   std::int64_t epoch_steady_ns = 0, double stats_period_s = 0.0);

  virtual pmt::pmt_t stats() const = 0;
};

}  // namespace gr::ncsmac
