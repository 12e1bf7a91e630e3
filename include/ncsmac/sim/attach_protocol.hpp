// Gives a simulation the MAC machines of a registered protocol: the simulator's node and
// gateway factories call the runtime-free mac::ProtocolFactory.
#pragma once

#include <memory>

#include "ncsmac/mac/protocol_factory.hpp"
#include "ncsmac/mac/protocol_spec.hpp"
#include "ncsmac/sim/simulation_config.hpp"

namespace ncsmac::sim {

// Sets config.make_node and config.make_gateway for `spec` and the config's loops (N and T_s)
// and returns the factory they share, whose spec() holds the defaults it decided. Throws
// std::invalid_argument as mac::ProtocolFactory does, or when the config has no loops.
std::shared_ptr<const mac::ProtocolFactory> attach_protocol(const mac::ProtocolSpec& spec,
                                                            SimulationConfig& config);
// The same with the gateway's scheduling policy made by `custom_policy` (a scheduled protocol
// only; mac::ProtocolFactory's custom-policy constructor).
std::shared_ptr<const mac::ProtocolFactory> attach_protocol(const mac::ProtocolSpec& spec,
                                                            SimulationConfig& config,
                                                            mac::PolicyMaker custom_policy);

}  // namespace ncsmac::sim
