#include "ncsmac/sim/attach_protocol.hpp"

#include "ncsmac/sim/loop_timing.hpp"

#include <stdexcept>
#include <utility>

namespace ncsmac::sim {

std::shared_ptr<const mac::ProtocolFactory> attach_protocol(const mac::ProtocolSpec& spec,
                                                            SimulationConfig& config) {
  return attach_protocol(spec, config, mac::PolicyMaker{});
}

std::shared_ptr<const mac::ProtocolFactory> attach_protocol(const mac::ProtocolSpec& spec,
                                                            SimulationConfig& config,
                                                            mac::PolicyMaker custom_policy) {
  if (config.loops.empty()) throw std::invalid_argument("attach_protocol: no loops");
  auto factory = std::make_shared<const mac::ProtocolFactory>(
      spec,
      mac::MacNetwork{config.loops.size(), config.sample_period, loop_sample_periods(config)},
      std::move(custom_policy));
  config.make_node = [factory](mac::LoopId loop, RandomStream random) {
    return factory->make_node(loop, random);
  };
  config.make_gateway = [factory](const GatewayContext& context, RandomStream) {
    return factory->make_gateway(context.error_models);
  };
  return factory;
}

}  // namespace ncsmac::sim
