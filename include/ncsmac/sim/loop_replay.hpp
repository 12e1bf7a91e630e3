// The loops of a run stepped over arrays from the updates their controllers received: the
// kernel of the batched ideal engine (sim/batched_ideal_engine.hpp) and of the MAC-pass engine
// (sim/mac_pass_engine.hpp). Every loop is scalar (n = m = 1) and steps as ScalarLoopBatch does
// (the estimate, its replay from x[ν] after an update, u = −L x̂, the KPI sums of eqs. meanAoI,
// simMSE and simLQG, the plant of eq. statespace with its normal draw from the loop's own
// plant-noise stream), the same operations in the same order per loop, so the results equal
// the event engine's bit for bit. Loops do not interact here: which updates reach which
// controller before which of its steps is all the MAC contributes.
#pragma once

#include <atomic>
#include <cstdint>
#include <span>
#include <vector>

#include "ncsmac/control/error_model.hpp"
#include "ncsmac/core/time.hpp"
#include "ncsmac/sim/delivery_log.hpp"
#include "ncsmac/sim/run_result.hpp"
#include "ncsmac/sim/simulation_config.hpp"

namespace ncsmac::sim {

// The largest before_step − generated_step among `deliveries` (at least 1): how many steps of
// states and inputs a replay keeps. 0 when a delivery is not replayable: an update that would
// inform its own or an earlier step (ν ≥ t), or a loop index out of range.
Step replay_history_steps(std::span<const ControllerDelivery> deliveries, std::size_t loop_count);

// What the loops' side of a run adds to `result` (which holds the MAC's counters already):
// steps 0 .. step_count − 1 of every loop of `config` (all scalar) in repetition `repetition`,
// the deliveries applied before the step they name (`deliveries` sorted by before_step, of one
// loop in the order delivered; `history_steps` from replay_history_steps). Writes each loop's
// and the network's mean estimation error and LQG cost, and, when `error_models` is not empty
// (one per loop), the AoI, MSE and nMSE means and max AoI as well (else `result` keeps them);
// the divergence flag and message of the first state, in sampling order, whose |x|² passes the
// threshold (loops sample at phases[k] + t·T_s; `phases` empty: all at t·T_s); steps_simulated.
// False when a state stops being finite: the event engine ends such a run early, so it has to
// run it. Throws SimulationStopped when `stop` is raised (read once per step).
// `kernel`: the best code the CPU has (AVX2 where it has it), or the portable one (scalar noise
// draws, SSE2 arithmetic), which gives the same bits (for tests on a CPU with AVX2).
enum class ReplayKernel { best, portable };
bool replay_loops(const SimulationConfig& config, std::uint64_t repetition,
                  std::span<const ControllerDelivery> deliveries, Step history_steps,
                  std::span<const ErrorModel* const> error_models, std::span<const TimeNs> phases,
                  const std::atomic<bool>& stop, RunResult& result,
                  ReplayKernel kernel = ReplayKernel::best);

}  // namespace ncsmac::sim
