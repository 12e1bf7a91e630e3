// Builds the node and gateway MAC machines of a ProtocolSpec: one mechanism (random access,
// beacon schedule, polling) and, for the scheduled ones, a ranking policy.
#pragma once

#include "ncsmac/sim/protocol_spec.hpp"
#include "ncsmac/sim/simulation_config.hpp"

namespace ncsmac::sim {

// Sets config.make_node and config.make_gateway for `spec` and the config's loops. Defaults
// that depend on N: SA's p = 1/N; ADRA's (δ, p) = the optimum of the ADRA formula with
// δ ≤ 1.5·N (theory/aoi_formulas.hpp). Throws std::invalid_argument for impossible values.
void attach_protocol(const ProtocolSpec& spec, SimulationConfig& config);

// The (δ, p) ADRA runs with for `spec` and N loops (explicit values or the defaults).
struct AdraParameters {
  int age_threshold = 1;
  double access_probability = 1.0;
};
AdraParameters adra_parameters(const ProtocolSpec& spec, std::size_t loop_count);

}  // namespace ncsmac::sim
