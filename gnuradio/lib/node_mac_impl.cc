#include "node_mac_impl.h"

#include <gnuradio/io_signature.h>

namespace gr::ncsmac {
namespace radio = ::ncsmac::radio;

node_mac::sptr node_mac::make(const std::string& protocol, const std::string& options,
                              int loop_count, int loop, double sample_period_ms, std::uint64_t seed,
                              std::uint64_t repetition, std::int64_t epoch_steady_ns,
                              double stats_period_s) {
  const radio::MacBlockConfig config = radio::make_mac_block_config(
      protocol, options, loop_count, sample_period_ms, seed, repetition);
  return gnuradio::make_block_sptr<node_mac_impl>(config, loop, epoch_steady_ns, stats_period_s);
}

node_mac_impl::node_mac_impl(const radio::MacBlockConfig& config, int loop,
                             std::int64_t epoch_steady_ns, double stats_period_s)
    : gr::block("node_mac", gr::io_signature::make(0, 0, 0), gr::io_signature::make(0, 0, 0)),
      runner_(*this, d_logger, radio::NodeDriver(config, loop), epoch_steady_ns, stats_period_s,
              static_cast<std::uint16_t>(loop)) {
  message_port_register_in(pmt::mp("app_in"));
  message_port_register_in(pmt::mp("phy_in"));
  message_port_register_out(pmt::mp("phy_out"));
  message_port_register_out(pmt::mp("stats"));
  set_msg_handler(pmt::mp("app_in"), [this](const pmt::pmt_t& message) {
    runner_.handle(message, [](radio::NodeDriver& driver, ::ncsmac::TimeNs now,
                               std::span<const std::uint8_t> bytes, radio::DriverOutput& out) {
      driver.on_app_datagram(now, bytes, out);
    });
  });
  set_msg_handler(pmt::mp("phy_in"), [this](const pmt::pmt_t& message) {
    runner_.handle(message, [](radio::NodeDriver& driver, ::ncsmac::TimeNs now,
                               std::span<const std::uint8_t> bytes,
                               radio::DriverOutput& out) { driver.on_phy_frame(now, bytes, out); });
  });
}

bool node_mac_impl::start() {
  runner_.start();
  return block::start();
}

bool node_mac_impl::stop() {
  runner_.stop();
  return block::stop();
}

}  // namespace gr::ncsmac
