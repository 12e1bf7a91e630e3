// What node_mac_impl and gateway_mac_impl share: the driver (NodeDriver or GatewayDriver) under
// one mutex, the scenario clock, the timer thread at the driver's next_wakeup(), the timer
// lateness samples, publishing what the driver produced as PDUs, and the stats (port, log).
//
// Every entry into the driver, from a message handler or the timer thread, holds `mutex_` and
// reads the clock inside it, so calls into the machine are serialised and their `now` never
// decreases (mac/time_contract.hpp). GNU Radio runs a block's handlers on the block's own
// thread, never two at once, but not serialised with a thread the block starts itself.
#pragma once

#include <gnuradio/basic_block.h>
#include <gnuradio/logger.h>

#include <chrono>
#include <cstdint>
#include <mutex>
#include <optional>
#include <span>

#include "driver_output.hpp"
#include "ncsmac/testbed/testbed_clock.hpp"
#include "ncsmac/testbed/timing_samples.hpp"
#include "pdu_bytes.h"
#include "stats_fields.hpp"
#include "wakeup_thread.hpp"

namespace ncsmac::radio {

template <class Driver>
class MacBlockRunner {
 public:
  // `block` publishes on the ports named phy_out and app_out, and stats; `radio` goes into
  // the metadata of every PDU to the PHY (0 the gateway, i loop i's node).
  MacBlockRunner(gr::basic_block& block, gr::logger_ptr logger, Driver driver,
                 std::int64_t epoch_steady_ns, double stats_period_s, std::uint16_t radio)
      : block_(block),
        logger_(std::move(logger)),
        driver_(std::move(driver)),
        epoch_given_(epoch_steady_ns > 0),
        clock_(epoch_given_ ? epoch_steady_ns : testbed::TestbedClock::steady_now_ns(), 1.0),
        stats_period_ns_(static_cast<DurationNs>(stats_period_s * 1e9)),
        radio_(pmt::from_long(radio)),
        timer_(
            mutex_, clock_, [this] { return next_wakeup(); },
            [this](TimeNs now, TimeNs) { fire(now); }) {}

  void start() {
    {
      const std::lock_guard lock(mutex_);
      // Without an epoch, scenario time 0 is the block's start, unless a message was handled
      // before it: its `now` came from the construction's clock, which then stays, so that
      // time never runs backwards for the machine.
      if (!epoch_given_ && !entered_) {
        clock_ = testbed::TestbedClock(testbed::TestbedClock::steady_now_ns(), 1.0);
      }
      next_stats_at_ =
          stats_period_ns_ > 0 ? std::optional<TimeNs>(stats_period_ns_) : std::nullopt;
    }
    timer_.start();
  }

  void stop() {
    timer_.stop();
    const std::lock_guard lock(mutex_);
    publish_stats();
  }

  // A message on an input port: `call(driver, now, bytes, out)` if it is a PDU of bytes,
  // else counted in not_pdus.
  template <class Call>
  void handle(const pmt::pmt_t& message, Call call) {
    {
      const std::lock_guard lock(mutex_);
      const auto bytes = pdu_bytes(message);
      if (!bytes) {
        ++not_pdus_;
        return;
      }
      entered_ = true;
      call(driver_, clock_.now(), *bytes, out_);
      publish();
    }
    timer_.notify();
  }

  pmt::pmt_t stats() const {
    const std::lock_guard lock(mutex_);
    return stats_dict(fields());
  }

 private:
  std::optional<TimeNs> next_wakeup() const {
    const std::optional<TimeNs> machine = driver_.next_wakeup();
    if (!next_stats_at_) return machine;
    if (!machine) return next_stats_at_;
    return std::min(*machine, *next_stats_at_);
  }

  void fire(TimeNs now) {
    if (next_stats_at_ && *next_stats_at_ <= now) {
      publish_stats();
      *next_stats_at_ += stats_period_ns_ * ((now - *next_stats_at_) / stats_period_ns_ + 1);
    }
    if (const std::optional<TimeNs> wanted = driver_.next_wakeup(); wanted && *wanted <= now) {
      const auto late = std::chrono::steady_clock::now() - clock_.to_steady(*wanted);
      lateness_.add(std::chrono::duration_cast<std::chrono::nanoseconds>(late).count());
      driver_.on_timer(now, out_);
      publish();
    }
  }

  void publish() {
    for (const auto& frame : out_.phy) {
      block_.message_port_pub(phy_out_, make_pdu(radio_key_, radio_, frame));
    }
    for (const AppDatagram& datagram : out_.app) {
      block_.message_port_pub(app_out_,
                              make_pdu(loop_key_, pmt::from_long(datagram.loop), datagram.bytes));
    }
    out_.clear();
  }

  std::vector<StatsField> fields() const {
    RadioCounters counters = driver_.counters();
    counters.not_pdus = not_pdus_;
    return stats_fields(driver_.mac_stats(), counters, lateness_.summary());
  }

  void publish_stats() {
    const std::vector<StatsField> f = fields();
    block_.message_port_pub(stats_port_, stats_dict(f));
    const std::string line = stats_line(f);
    logger_->info(
        line);  // no format arguments: GNU Radio's wrapper cannot check them at compile time
  }

  gr::basic_block& block_;
  gr::logger_ptr logger_;
  mutable std::mutex mutex_;
  Driver driver_;
  DriverOutput out_;
  bool epoch_given_;
  testbed::TestbedClock clock_;
  bool entered_ = false;  // a handler called the driver (guarded by mutex_)
  DurationNs stats_period_ns_;
  std::optional<TimeNs> next_stats_at_;
  testbed::TimingSamples lateness_;
  std::uint64_t not_pdus_ = 0;
  const pmt::pmt_t radio_;
  const pmt::pmt_t radio_key_ = pmt::mp("radio");
  const pmt::pmt_t loop_key_ = pmt::mp("loop");
  const pmt::pmt_t phy_out_ = pmt::mp("phy_out");
  const pmt::pmt_t app_out_ = pmt::mp("app_out");
  const pmt::pmt_t stats_port_ = pmt::mp("stats");
  WakeupThread timer_;
};

}  // namespace ncsmac::radio
