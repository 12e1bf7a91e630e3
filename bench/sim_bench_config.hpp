// The simulator benchmark's scenarios, shared by sim_bench (wall-clock throughput) and
// sim_run (one run, for instruction counts under callgrind: bench/count_instructions), for
// every registered protocol (mac/protocol_registry.hpp).
#pragma once

#include <array>
#include <cstddef>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "ncsmac/control/loop_catalogue.hpp"
#include "ncsmac/sim/presets.hpp"
#include "ncsmac/mac/protocol_spec.hpp"
#include "ncsmac/sim/attach_protocol.hpp"
#include "ncsmac/sim/simulator.hpp"

namespace ncsmac::sim {

inline LoopSetup loop_setup(const char* class_name) {
  const LoopClass loop_class = builtin_loop_class(class_name);
  return LoopSetup{loop_class.name, loop_class.system, design_lqr(loop_class.system), std::nullopt};
}

// N loops (scalar: the classes easy, mid, hard repeating; or N pendulums), 10 ms sampling and
// slots, a preset (`lab`: random phases, the lab's radios; `ideal`: every loop samples at
// t·T_s on a lossless medium, sim/presets.hpp), `steps` steps, the paper's evaluation window
// scaled to the run.
inline SimulationConfig make_config(std::string_view protocol, bool pendulum, std::size_t n,
                                    Step steps, std::string_view preset = "lab") {
  SimulationConfig config;
  if (pendulum) {
    const LoopSetup setup = loop_setup("pendulum");
    config.loops.assign(n, setup);
  } else {
    const std::array<LoopSetup, 3> classes = {loop_setup("easy"), loop_setup("mid"),
                                              loop_setup("hard")};
    for (std::size_t i = 0; i < n; ++i) config.loops.push_back(classes[i % 3]);
  }
  config.sample_period = 10 * kMillisecond;
  config.step_count = steps;
  // The paper's window, 501..2500 of 3000, scaled to the run.
  config.window = EvaluationWindow{steps / 6, steps * 5 / 6 - 1};
  config.divergence_threshold = std::numeric_limits<double>::infinity();
  config.seed = 1;
  mac::ProtocolSpec spec;
  spec.name = std::string(protocol);
  spec.slot_duration = 10 * kMillisecond;
  if (!apply_preset(preset, spec, config)) {
    throw std::invalid_argument("preset must be lab or ideal, got " + std::string(preset));
  }
  attach_protocol(spec, config);
  return config;
}

// The steps of a BM_Sim run: 30 s simulated at N = 15, 3 s at N = 1000.
inline Step bench_steps(std::size_t n) { return n <= 15 ? 3000 : 300; }

}  // namespace ncsmac::sim
