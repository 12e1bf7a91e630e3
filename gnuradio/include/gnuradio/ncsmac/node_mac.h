// node_mac: loop `loop`'s node MAC machine of any registered protocol (mac::ProtocolFactory),
// as a message-only GNU Radio block (docs/radios.md).
//   app_in   PDUs of the testbed's app protocol: the plant's samples (docs/app-protocol.md)
//   phy_in   PDUs of one wire-format frame each, as the PHY decoded them (docs/wire-format.md)
//   phy_out  PDUs of the frames the machine sends, metadata {radio: loop}
//   stats    a dictionary of the machine's MacStats, the ports' counters and the timer
//            lateness, every stats_period_s (0: only at stop) and at stop; also in the log
// The machine's timers run on a thread of the block at next_wakeup(), serialised with the
// message handlers by one mutex. Malformed PDUs are counted (stats) and change nothing.
#pragma once

#include <gnuradio/block.h>
#include <gnuradio/ncsmac/api.h>

#include <cstdint>
#include <memory>
#include <string>

namespace gr::ncsmac {

class NCSMAC_API node_mac : virtual public gr::block {
 public:
  using sptr = std::shared_ptr<node_mac>;

  // protocol: a registered protocol's name; options: "key=value ..." of the scenario's
  // [protocol] keys; loop_count N and loop 1..N; sample_period_ms T_s; seed and repetition of
  // the machine's random stream (the simulator's); epoch_steady_ns: scenario time 0 as a
  // steady-clock reading in ns (CLOCK_MONOTONIC, Python's time.monotonic_ns()), or ≤ 0 for
  // the block's start. std::invalid_argument naming the parameter for bad values.
  static sptr make(const std::string& protocol, const std::string& options, int loop_count,
                   int loop, double sample_period_ms = 10.0, std::uint64_t seed = 1,
                   std::uint64_t repetition = 0, std::int64_t epoch_steady_ns = 0,
                   double stats_period_s = 0.0);

  // The current stats dictionary (what the stats port publishes).
  virtual pmt::pmt_t stats() const = 0;
};

}  // namespace gr::ncsmac
