// Each loop's own sampling grid (the paper's system model gives loop i its own period T_i; its
// evaluation uses one T_s for all). A loop's steps are its own: step t of loop i is sampled at
// phase_i + t · T_i, and its AoI counts T_i's. The run's length and its evaluation window are
// given in the network's steps (timing.sample_period_ms, T_s, the shortest period) and taken in
// time, so every loop's window covers the same seconds:
//   window of loop i = its steps t with t · T_i in [first · T_s, (last + 1) · T_s),
//   steps of loop i  = its steps t with t · T_i < step_count · T_s,
// both the network's own for T_i = T_s. (The paper's steps 501..2500 of 3000 at 10 ms are
// steps 251..1250 of 1500 for a loop at 20 ms.)
#pragma once

#include <cstddef>
#include <vector>

#include "ncsmac/control/loop_metrics.hpp"
#include "ncsmac/core/step.hpp"
#include "ncsmac/core/time.hpp"
#include "ncsmac/sim/simulation_config.hpp"

namespace ncsmac::sim {

// T_i of loop index + 1: its own, or the network's.
DurationNs loop_sample_period(const SimulationConfig& config, std::size_t index);
// Every loop's T_i (index loop − 1) when some loop has a period of its own; empty when every
// loop samples at config.sample_period (mac::MacNetwork::loop_sample_periods).
std::vector<DurationNs> loop_sample_periods(const SimulationConfig& config);
// The steps loop index + 1 runs, 0 .. loop_step_count − 1.
Step loop_step_count(const SimulationConfig& config, std::size_t index);
// Its evaluation window in its own steps (empty when no step of it falls in the window).
EvaluationWindow loop_window(const SimulationConfig& config, std::size_t index);
// The same for a loop at `period` on a network of `network_period` and `network_window`.
EvaluationWindow window_at(const EvaluationWindow& network_window, DurationNs network_period,
                           DurationNs period);

}  // namespace ncsmac::sim
