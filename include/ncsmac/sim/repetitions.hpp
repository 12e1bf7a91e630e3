// Independent repetitions of one configuration, spread over threads. Repetition r always uses
// the streams of repetition r, and results come back in repetition order, so the outcome does
// not depend on the thread count.
#pragma once

#include <functional>
#include <vector>

#include "ncsmac/sim/run_result.hpp"
#include "ncsmac/sim/simulation_config.hpp"

namespace ncsmac::sim {

// Called after each finished repetition (from the thread that ran it, serialised by a lock):
// finished count, total.
using ProgressCallback = std::function<void(std::size_t, std::size_t)>;

// threads = 0: one per hardware thread. A repetition that throws rethrows in the caller
// after the others have finished.
std::vector<RunResult> run_repetitions(const SimulationConfig& config, std::size_t repetitions,
                                       std::size_t threads = 0,
                                       const ProgressCallback& progress = {});

}  // namespace ncsmac::sim
