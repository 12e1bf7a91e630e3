// What the event engine can record of a run for the engines that replay the loops over arrays
// (sim/loop_replay.hpp): every update the gateway handed to a controller, and whether all loops
// sampled at one instant per sampling period; in a MAC pass (sim/mac_pass_engine.hpp) also what
// the replay needs of the run's loops.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "ncsmac/control/error_model.hpp"
#include "ncsmac/core/step.hpp"
#include "ncsmac/core/time.hpp"

namespace ncsmac::sim {

// The gateway delivered loop `loop_index + 1`'s update sampled at its step `generated_step`
// after that loop's samples of steps 0 .. before_step − 1 and before its sample of before_step.
struct ControllerDelivery {
  Step before_step = 0;
  std::uint32_t loop_index = 0;
  Step generated_step = 0;
};

struct DeliveryLog {
  std::vector<ControllerDelivery> deliveries;  // in the order the gateway delivered them
  // Every loop samples at the same instant of each period, in index order (one sampling group).
  bool one_sampling_instant = false;
  // Set by the caller for a MAC pass: the run steps no plant and no controller (the MAC never
  // reads a state, docs/divergence.md; an update carries 0 for it), and records each loop's
  // sampling phase and error model here for the replay.
  bool mac_pass = false;
  bool mac_pass_failed = false;  // set by the pass: a sample asked for something (run the events)
  std::vector<TimeNs> phases;
  std::vector<std::shared_ptr<const ErrorModel>> error_models;
};

}  // namespace ncsmac::sim
