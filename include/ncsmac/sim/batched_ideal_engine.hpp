// The batched ideal engine: the repetitions of an ideal-preset scenario with a scheduled
// protocol, without events or MAC calls, with the event engine's results bit for bit.
//
// Why it can: a scheduled protocol's machines (beacon schedule, polling) draw no random numbers
// and decide from ages, reliabilities and the loops' error models only, never from a sampled
// state; on a lossless medium, with no processing jitter and every loop sampling at t·T_s,
// nothing in the MAC path depends on the plants' noise or the repetition. So which update
// (loop, sampled at step ν) reaches its controller before which step's samples, and every frame
// counter, are the same in every repetition, as are the AoI, MSE(Δ) and nMSE(Δ) sums. The
// engine records them once per configuration from one event-engine run (an IdealSchedule) and
// then steps the loops alone: per loop and step the estimate, u = −L x̂, the two noise-dependent
// KPI sums (estimation error, LQG cost) and the plant with its normal draw, the same operations
// in the same order as ScalarLoopBatch, each loop on its own plant-noise stream.
//
// It applies (batched_ideal_refusal returns "") when: the machines are attach_protocol's for a
// beacon-schedule or polling protocol with a registered policy; every loop is scalar (n = m = 1)
// with the default uplink; no trace is asked for; the sampling phases are aligned; there is no
// processing jitter and no spread of received powers; the medium's default link loses nothing.
// The recording run must also show every loop sampling at one instant per period. A run whose
// state stops being finite is run again by the event engine (it ends early there).
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "ncsmac/sim/delivery_log.hpp"
#include "ncsmac/sim/run_result.hpp"
#include "ncsmac/sim/simulation_config.hpp"
#include "ncsmac/sim/simulator.hpp"

namespace ncsmac::sim {

// Why the batched ideal engine does not apply to `config`; empty when it does.
std::string batched_ideal_refusal(const SimulationConfig& config);

// What a recording run fixes for every repetition of one configuration.
struct IdealSchedule {
  std::vector<ControllerDelivery> deliveries;  // by before_step, as the gateway delivered them
  Step history_steps = 1;  // the largest before_step − generated_step among them
  // The recording run's result: its frame and poll counters and per-loop and network AoI, MSE
  // and nMSE means are every repetition's.
  RunResult recorded;
};

// Runs repetition `repetition` through a MAC pass and the replay (sim/mac_pass_engine.hpp), or
// the event engine where the pass gives way, recording its schedule. Returns the run's result
// and the schedule, or no schedule when the run ended early (a state stopped being finite) or
// the loops did not sample at one instant. std::invalid_argument when
// batched_ideal_refusal(config) is not empty.
struct RecordedRun {
  RunResult result;
  std::optional<IdealSchedule> schedule;
  bool one_sampling_instant = false;  // every loop sampled at t·T_s, in index order
};
RecordedRun record_ideal_schedule(const SimulationConfig& config, std::uint64_t repetition,
                                  const std::atomic<bool>& stop = kNeverStop);

// Repetition `repetition` of `config` from `schedule` (recorded for this config), bit for bit
// what the event engine gives; nullopt when a state stops being finite (the event engine then
// ends the run early: run it there). Throws SimulationStopped as simulate does.
std::optional<RunResult> run_ideal_schedule(const IdealSchedule& schedule,
                                            const SimulationConfig& config,
                                            std::uint64_t repetition,
                                            const std::atomic<bool>& stop = kNeverStop);

// simulate()'s dispatch: nullopt when the engine does not apply (run the event engine);
// otherwise the repetition's result, from the schedule cached for this config (recorded by the
// first repetition that asks; one asked meanwhile by another thread runs on the event engine).
std::optional<RunResult> simulate_batched_ideal(const SimulationConfig& config,
                                                std::uint64_t repetition,
                                                const std::atomic<bool>& stop);

// The schedules recorded for one attach_protocol's machines, one per configuration that differs
// in anything a schedule depends on (a few at most: a config copied and changed). Thread-safe.
class IdealScheduleCache {
 public:
  struct Entry;
  IdealScheduleCache();
  ~IdealScheduleCache();
  IdealScheduleCache(const IdealScheduleCache&) = delete;
  IdealScheduleCache& operator=(const IdealScheduleCache&) = delete;

 private:
  friend std::optional<RunResult> simulate_batched_ideal(const SimulationConfig&, std::uint64_t,
                                                         const std::atomic<bool>&);
  std::mutex mutex_;
  std::vector<std::unique_ptr<Entry>> entries_;
};

}  // namespace ncsmac::sim
