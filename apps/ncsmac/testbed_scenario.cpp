#include "testbed_scenario.hpp"

namespace ncsmac::cli {

testbed::TestbedSetup testbed_setup(const RunScenario& scenario, std::uint64_t repetition) {
  const sim::SimulationConfig& sim = scenario.simulation;
  testbed::TestbedSetup setup;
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
