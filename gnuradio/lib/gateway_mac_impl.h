// The gateway_mac block (include/gnuradio/ncsmac/gateway_mac.h): a GatewayDriver run by
// MacBlockRunner.
#pragma once

#include <gnuradio/ncsmac/gateway_mac.h>

#include "gateway_driver.hpp"
#include "mac_block_runner.h"

namespace gr::ncsmac {

class gateway_mac_impl : public gateway_mac {
 public:
  gateway_mac_impl(::ncsmac::radio::GatewayDriver driver, std::int64_t epoch_steady_ns,
                   double stats_period_s);

  bool start() override;
  bool stop() override;
  pmt::pmt_t stats() const override { return runner_.stats(); }

 private:
  ::ncsmac::radio::MacBlockRunner<::ncsmac::radio::GatewayDriver> runner_;
};

}  // namespace gr::ncsmac
