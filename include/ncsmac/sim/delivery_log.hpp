// What the event engine can record of a run for the batched ideal engine
// (sim/batched_ideal_engine.hpp): every update the gateway handed to a controller, and whether
// all loops sampled at one instant per sampling period.
#pragma once

#include <cstdint>
#include <vector>

#include "ncsmac/core/step.hpp"

namespace ncsmac::sim {

// The gateway delivered loop `loop_index + 1`'s update sampled at step `generated_step` before
// the loops' samples of step `before_step` (and after those of step before_step − 1).
struct ControllerDelivery {
  Step before_step = 0;
  std::uint32_t loop_index = 0;
  Step generated_step = 0;
};

struct DeliveryLog {
  std::vector<ControllerDelivery> deliveries;  // in the order the gateway delivered them
  // Every loop samples at the same instant of each period, in index order (one sampling group).
  bool one_sampling_instant = false;
};

}  // namespace ncsmac::sim
