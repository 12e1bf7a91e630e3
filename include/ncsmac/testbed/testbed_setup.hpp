// What every testbed process needs to know of a scenario, in memory, without the scenario or
// simulator layers: the loops, the protocol, the timing, the medium, the seed and the
// repetition. The CLI fills it from the same scenario file `ncsmac run` reads, so a testbed
// run and a simulation of one scenario use the same models, streams and parameters.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ncsmac/control/loop_metrics.hpp"
#include "ncsmac/control/lqr.hpp"
#include "ncsmac/control/lti_system.hpp"
#include "ncsmac/core/step.hpp"
#include "ncsmac/core/time.hpp"
#include "ncsmac/mac/frame.hpp"
#include "ncsmac/mac/protocol_spec.hpp"
#include "ncsmac/medium/medium.hpp"

namespace ncsmac::testbed {

struct TestbedLoop {
  std::string class_name;
  LtiSystem system;
  LqrDesign design;
  std::optional<medium::LinkModel> uplink;  // this node's link to the gateway, if overridden
};

struct TestbedSetup {
  std::vector<TestbedLoop> loops;  // loop i + 1 is loops[i]
  mac::ProtocolSpec protocol;
  DurationNs sample_period = 10 * kMillisecond;
  Step step_count = 3000;  // steps 0 .. step_count − 1
  EvaluationWindow window{501, 2500};
  bool random_phases = true;        // each loop samples at its own phase in [0, T_s)
  DurationNs processing_delay = 0;  // a radio waits this + U[0, jitter] before each frame
  DurationNs processing_jitter = 0;
  std::optional<DurationNs> data_airtime;  // overrides of the medium's airtime
  std::optional<DurationNs> control_airtime;
  medium::MediumConfig medium;
  double rx_power_spread_db = 0;  // node → gateway powers spread as in the simulator
  std::uint64_t seed = 1;
  std::uint64_t repetition = 0;

  std::size_t loop_count() const { return loops.size(); }
  const TestbedLoop& loop(mac::LoopId id) const;  // std::out_of_range outside 1..N
};

// Loop `id`'s sampling phase in [0, T_s): the simulator's draw for the same seed and
// repetition (RandomStream(seed, timing, id, repetition)), 0 with aligned phases.
DurationNs sampling_phase(const TestbedSetup& setup, mac::LoopId id);

// When loop `id` samples step t: phase + t·T_s (scenario time, ns since the epoch).
TimeNs sampling_instant(const TestbedSetup& setup, mac::LoopId id, Step t);

}  // namespace ncsmac::testbed
