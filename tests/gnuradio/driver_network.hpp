// A gateway driver and N node drivers on an ideal broadcast channel in virtual time, for the
// driver tests: every frame reaches every other radio `airtime` after it was sent (no loss, no
// collisions), each loop samples every T_s at phase `sample_phase`, and timers run exactly at
// next_wakeup(). What the gateway forwards is decoded and counted per loop.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "gateway_driver.hpp"
#include "node_driver.hpp"

namespace ncsmac::radio::testing {

struct NetworkResult {
  std::vector<std::uint64_t> updates_per_loop;  // index loop − 1
  std::uint64_t stale_updates = 0;              // an update older than the loop's last one
  mac::MacStats gateway;
  std::uint64_t rejected = 0;  // every driver's app and PHY rejections, summed
};

NetworkResult run_driver_network(const MacBlockConfig& config, DurationNs airtime,
                                 DurationNs sample_phase, TimeNs duration);

}  // namespace ncsmac::radio::testing
