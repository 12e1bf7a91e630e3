// The discrete-event simulator: drives the loops (plants, controllers), the node and gateway
// MAC state machines and the medium with integer-nanosecond time. One run is single-threaded
// and deterministic: the same config, seed and repetition give the same RunResult bit for bit.
//
// Per sampling instant t of loop i (at phase_i + t·T_s), in the paper's order: the plant
// samples x[t]; the controller forms x̂[t] from the freshest update with ν < t and applies
// u[t]; the node's MAC gets the update (t, x[t]). A frame a MAC asks for starts after the
// radio's processing delay (+ jitter) once the radio is free, occupies the medium for its
// airtime, and at its end every addressed radio that decodes it hands it to its MAC. Updates
// the gateway delivers reach their controller at once (plant and controller share a host,
// as in the paper's lab).
#pragma once

#include <atomic>
#include <stdexcept>

#include "ncsmac/sim/delivery_log.hpp"
#include "ncsmac/sim/run_result.hpp"
#include "ncsmac/sim/simulation_config.hpp"

namespace ncsmac::sim {

// Thrown by simulate when its stop flag was raised: the run is abandoned half-way and has no
// result (a caller stores nothing of it).
class SimulationStopped : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The flag of a run nobody stops.
inline const std::atomic<bool> kNeverStop{false};

// The run reads `stop` once per sampling period of simulated time (at the end of each round of
// the loops' sampling instants) and throws SimulationStopped once it is true.
// Where the batched ideal engine applies (sim/batched_ideal_engine.hpp: the ideal preset with a
// scheduled protocol, among others) it runs the repetition, with the same result bit for bit;
// else where the MAC-pass engine does (sim/mac_pass_engine.hpp: a scheduled protocol on any
// medium, the lab preset included), that one; elsewhere the event engine.
RunResult simulate(const SimulationConfig& config, std::uint64_t repetition,
                   const std::atomic<bool>& stop = kNeverStop);

// The event engine alone, whatever the configuration; with `log`, it records there what the
// batched ideal engine replays, or (log->mac_pass) runs a MAC pass (sim/delivery_log.hpp).
RunResult simulate_events(const SimulationConfig& config, std::uint64_t repetition,
                          const std::atomic<bool>& stop = kNeverStop, DeliveryLog* log = nullptr);

}  // namespace ncsmac::sim
