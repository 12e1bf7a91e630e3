#include "gateway_mac_impl.h"

#include <gnuradio/io_signature.h>

namespace gr::ncsmac {
namespace radio = ::ncsmac::radio;

gateway_mac::sptr gateway_mac::make(const std::string& protocol, const std::string& options,
                                    int loop_count, const std::vector<std::string>& loop_classes,
                                    double sample_period_ms, std::uint64_t seed,
                                    std::uint64_t repetition, std::int64_t epoch_steady_ns,
                                    double stats_period_s) {
  const radio::MacBlockConfig config = radio::make_mac_block_config(
      protocol, options, loop_count, sample_period_ms, seed, repetition);
  std::vector<std::unique_ptr<::ncsmac::ErrorModel>> models;
  if (!loop_classes.empty()) {
    models = radio::error_models_of(loop_classes, config.network.loop_count);
  }
  return gnuradio::make_block_sptr<gateway_mac_impl>(
      radio::GatewayDriver(config, std::move(models)), epoch_steady_ns, stats_period_s);
}

gateway_mac_impl::gateway_mac_impl(radio::GatewayDriver driver, std::int64_t epoch_steady_ns,
                                   double stats_period_s)
    : gr::block("gateway_mac", gr::io_signature::make(0, 0, 0), gr::io_signature::make(0, 0, 0)),
      runner_(*this, d_logger, std::move(driver), epoch_steady_ns, stats_period_s, 0) {
  message_port_register_in(pmt::mp("phy_in"));
  message_port_register_out(pmt::mp("phy_out"));
  message_port_register_out(pmt::mp("app_out"));
  message_port_register_out(pmt::mp("stats"));
  set_msg_handler(pmt::mp("phy_in"), [this](const pmt::pmt_t& message) {
    runner_.handle(message, [](radio::GatewayDriver& gateway, ::ncsmac::TimeNs now,
                               std::span<const std::uint8_t> bytes, radio::DriverOutput& out) {
      gateway.on_phy_frame(now, bytes, out);
    });
  });
}

bool gateway_mac_impl::start() {
  runner_.start();
  return block::start();
}

bool gateway_mac_impl::stop() {
  runner_.stop();
  return block::stop();
}

}  // namespace gr::ncsmac
