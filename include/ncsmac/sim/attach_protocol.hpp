// Gives a simulation the MAC machines of a registered protocol: the simulator's node and
// gateway factories call the runtime-free mac::ProtocolFactory.
#pragma once

#include <memory>

#include "ncsmac/mac/protocol_factory.hpp"
#include "ncsmac/mac/protocol_spec.hpp"
#include "ncsmac/sim/simulation_config.hpp"

namespace ncsmac::sim {

class IdealScheduleCache;

// The factories attach_protocol sets: named types, so that the batched ideal engine can tell
// (std::function::target) that a config's machines are a registered protocol's and which.
struct ProtocolNodeMaker {
  std::shared_ptr<const mac::ProtocolFactory> factory;
  std::unique_ptr<mac::NodeMac> operator()(mac::LoopId loop, RandomStream random) const {
    return factory->make_node(loop, random);
  }
};
struct ProtocolGatewayMaker {
  std::shared_ptr<const mac::ProtocolFactory> factory;
  bool custom_policy = false;  // the policy is not a registered one
  // The delivery schedules the batched ideal engine recorded for these machines, shared by the
  // copies of the config (sim/batched_ideal_engine.hpp).
  std::shared_ptr<IdealScheduleCache> schedules;
  std::unique_ptr<mac::GatewayMac> operator()(const GatewayContext& context, RandomStream) const {
    return factory->make_gateway(context.error_models);
  }
};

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
