#include "testbed_scenario.hpp"

#include <fmt/format.h>

namespace ncsmac::cli {

testbed::TestbedSetup testbed_setup(const RunScenario& scenario, std::uint64_t repetition) {
  const sim::SimulationConfig& sim = scenario.simulation;
  testbed::TestbedSetup setup;
  for (std::size_t i = 0; i < sim.loops.size(); ++i) {
    if (sim.loops[i].sample_period) {
      throw ConfigError(scenario.file.file, "network.sample_periods_ms",
                        fmt::format("loop {} has a sampling period of its own; the testbed runs "
                                    "every loop at timing.sample_period_ms (per-loop periods are "
                                    "for ncsmac run and ncsmac bound)",
                                    i + 1));
    }
  }
  for (const sim::LoopSetup& loop : sim.loops) {
    setup.loops.push_back(
        testbed::TestbedLoop{loop.class_name, loop.system, loop.design, loop.uplink});
  }
  setup.protocol = scenario.protocol;
  setup.sample_period = sim.sample_period;
  setup.step_count = sim.step_count;
  setup.window = sim.window;
  setup.random_phases = sim.phases == sim::PhaseMode::random;
  setup.processing_delay = sim.processing_delay;
  setup.processing_jitter = sim.processing_jitter;
  setup.data_airtime = sim.data_airtime;
  setup.control_airtime = sim.control_airtime;
  setup.medium = sim.medium;
  setup.rx_power_spread_db = sim.rx_power_spread_db;
  setup.seed = sim.seed;
  setup.repetition = repetition;
  return setup;
}

}  // namespace ncsmac::cli
