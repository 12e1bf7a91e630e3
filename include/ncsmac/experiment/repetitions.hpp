// Independent repetitions of one configuration, spread over threads by run_tasks (one task per
// repetition). Repetition r always uses the streams of repetition r, and results come back in
// repetition order, so the outcome does not depend on the thread count.
#pragma once

#include <functional>
#include <vector>

#include "ncsmac/sim/run_result.hpp"
#include "ncsmac/sim/simulation_config.hpp"

namespace ncsmac::experiment {

// Called on the calling thread after each finished repetition: finished count, total.
using ProgressCallback = std::function<void(std::size_t, std::size_t)>;

// threads = 0: one per hardware thread. When repetitions throw, the others still run; then
// std::runtime_error names the first failed repetition and its error.
std::vector<sim::RunResult> run_repetitions(const sim::SimulationConfig& config,
                                            std::size_t repetitions, std::size_t threads = 0,
                                            const ProgressCallback& progress = {});

}  // namespace ncsmac::experiment
