// The node_mac block (include/gnuradio/ncsmac/node_mac.h): a NodeDriver run by MacBlockRunner.
#pragma once

#include <gnuradio/ncsmac/node_mac.h>

#include "mac_block_runner.h"
#include "node_driver.hpp"

namespace gr::ncsmac {

class node_mac_impl : public node_mac {
 public:
  node_mac_impl(const ::ncsmac::radio::MacBlockConfig& config, int loop,
                std::int64_t epoch_steady_ns, double stats_period_s);

  bool start() override;
  bool stop() override;
  pmt::pmt_t stats() const override { return runner_.stats(); }

 private:
  ::ncsmac::radio::MacBlockRunner<::ncsmac::radio::NodeDriver> runner_;
};

}  // namespace gr::ncsmac
