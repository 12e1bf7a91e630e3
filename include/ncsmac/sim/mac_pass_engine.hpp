// The MAC-pass engine: a repetition of a scheduled protocol on any medium (the lab preset's
// random sampling phases, processing jitter, spread powers and capture, lossy links), with the
// event engine's results bit for bit, in two passes.
//
// Why it can: the MAC never reads a plant's state (docs/divergence.md), so the event engine
// can run a repetition's nodes, gateway, medium and random streams alone, with every sampling
// instant handed to its node as it is and no plant or controller stepped (a MAC pass; an
// update carries 0 for its state). That pass gives every frame and poll counter and records
// which update reached which controller before which of that loop's own steps
// (DeliveryLog). The loops do not interact otherwise, so the replay (sim/loop_replay.hpp)
// then steps every loop over arrays, each on its own plant-noise stream and phase, and adds
// the KPI sums, the AoI ones included. A repetition whose state stops being finite (the
// event engine ends it early), or in which a node's sample asked for something or moved its
// wakeup (it would have been queued before events the pass had handled), is run again by the
// event engine.
//
// It applies (mac_pass_refusal returns "") when the machines are attach_protocol's for a
// beacon-schedule or polling protocol with a registered policy, every loop is scalar
// (n = m = 1) and samples at the network's period, and no trace is asked for. simulate() uses
// it where the batched ideal engine (which needs the ideal preset) does not apply.
#pragma once

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ncsmac/sim/delivery_log.hpp"
#include "ncsmac/sim/run_result.hpp"
#include "ncsmac/sim/simulation_config.hpp"

namespace ncsmac::sim {

// Why the MAC-pass engine does not apply to `config`; empty when it does.
std::string mac_pass_refusal(const SimulationConfig& config);

// Repetition `repetition` of `config` through a MAC pass and the replay; nullopt when the
// engine does not apply or a state stopped being finite (run the event engine then). Throws
// SimulationStopped as simulate does.
std::optional<RunResult> simulate_mac_pass(const SimulationConfig& config, std::uint64_t repetition,
                                           const std::atomic<bool>& stop);
// The same, handing the pass's deliveries in step order to `deliveries` when it returns a result
// (the batched ideal engine keeps them as its schedule).
std::optional<RunResult> simulate_mac_pass(const SimulationConfig& config, std::uint64_t repetition,
                                           const std::atomic<bool>& stop,
                                           std::vector<ControllerDelivery>& deliveries);

}  // namespace ncsmac::sim
