// The testbed's view of a scenario file: the same RunScenario `ncsmac run` loads
// (scenario/run_scenario.hpp), turned into the testbed layer's TestbedSetup for one
// repetition. Every testbed process loads the file itself with the same --set overrides.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ncsmac/scenario/run_scenario.hpp"
#include "ncsmac/testbed/testbed_setup.hpp"

namespace ncsmac::cli {

testbed::TestbedSetup testbed_setup(const RunScenario& scenario, std::uint64_t repetition);

}  // namespace ncsmac::cli
