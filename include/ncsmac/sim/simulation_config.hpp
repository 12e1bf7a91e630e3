// Everything one simulation run needs, in memory (the scenario file layer builds it).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ncsmac/control/error_model.hpp"
#include "ncsmac/control/loop_metrics.hpp"
#include "ncsmac/control/lqr.hpp"
#include "ncsmac/core/random_stream.hpp"
#include "ncsmac/core/time.hpp"
#include "ncsmac/mac/gateway_mac.hpp"
#include "ncsmac/mac/node_mac.hpp"
#include "ncsmac/medium/medium.hpp"

namespace ncsmac::sim {

// The one definition of divergence (docs/divergence.md): a run diverges when a loop's state
// x[t+1] has a squared norm above the threshold (or not finite). The run goes on until a
// state is not finite (its AoI and frame counts stay meaningful). 1e10 is
// |x| = 1e5 in the state's units: 10^5 noise standard deviations for the paper's scalar loops
// (Σ = 1), far outside any region where a linear model holds or an actuator keeps up.
inline constexpr double kDefaultDivergenceThreshold = 1e10;

struct LoopSetup {
  std::string class_name;
  LtiSystem system;
  LqrDesign design;
  // This node's link to the gateway, replacing the medium's default link and the random
  // rx_power_spread_db draw; nullopt: the default.
  std::optional<medium::LinkModel> uplink;
  // This loop's own sampling period T_i (≥ the config's sample_period, the shortest; `system`
  // is its model at T_i); nullopt: the config's. sim/loop_timing.hpp says what follows from it.
  std::optional<DurationNs> sample_period{};
};

// How loops' sampling instants sit relative to each other (each plant was its own process in
// the paper's lab, so phases were unsynchronised).
enum class PhaseMode {
  random,   // phase_i uniform in [0, T_i), drawn per loop and repetition
  aligned,  // every loop samples at t·T_i
};

// What the protocol factory gets to build the machines of one run.
struct GatewayContext {
  std::size_t loop_count = 0;
  DurationNs sample_period = 0;
  std::vector<const ErrorModel*> error_models;  // index i: loop i + 1
};
using NodeFactory =
    std::function<std::unique_ptr<mac::NodeMac>(mac::LoopId loop, RandomStream rng)>;
using GatewayFactory =
    std::function<std::unique_ptr<mac::GatewayMac>(const GatewayContext& context, RandomStream rng)>;

struct SimulationConfig {
  std::vector<LoopSetup> loops;  // loop i + 1 is loops[i]
  DurationNs sample_period = 10 * kMillisecond;
  // Steps 0 .. step_count − 1 are simulated (the paper: 30 s at 100 Hz = 3000 steps).
  Step step_count = 3000;
  EvaluationWindow window{501, 2500};
  PhaseMode phases = PhaseMode::random;

  // Before each transmission a radio spends processing_delay + U[0, processing_jitter].
  DurationNs processing_delay = 0;
  DurationNs processing_jitter = 0;
  // Airtime overrides: data frames and control frames (beacon, poll, ack); nullopt: from the
  // frame's size by the medium (preamble + bits / bit rate).
  std::optional<DurationNs> data_airtime;
  std::optional<DurationNs> control_airtime;
  medium::MediumConfig medium;
  // Node → gateway received powers: uniform in default_link.rx_power_dbm ± spread/2, drawn
  // per node and repetition (radios at different distances; enables capture).
  double rx_power_spread_db = 0;

  NodeFactory make_node;
  GatewayFactory make_gateway;

  std::uint64_t seed = 1;
  // Loops (1-based ids) whose per-step trace (t, Δ, x, x̂, u) is recorded.
  std::vector<mac::LoopId> traced_loops;
  // A state whose squared norm exceeds this (or is not finite) makes the run diverged
  // (run.divergence_threshold); a state that is not finite ends it.
  double divergence_threshold = kDefaultDivergenceThreshold;
};

}  // namespace ncsmac::sim
