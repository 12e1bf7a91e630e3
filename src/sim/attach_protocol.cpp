#include "ncsmac/sim/attach_protocol.hpp"

#include "ncsmac/sim/loop_timing.hpp"

#include <stdexcept>
#include <utility>

#include "ncsmac/sim/batched_ideal_engine.hpp"

namespace ncsmac::sim {

std::shared_ptr<const mac::ProtocolFactory> attach_protocol(const mac::ProtocolSpec& spec,
                                                            SimulationConfig& config) {
  return attach_protocol(spec, config, mac::PolicyMaker{});
}

std::shared_ptr<const mac::ProtocolFactory> attach_protocol(const mac::ProtocolSpec& spec,
                                                            SimulationConfig& config,
                                                            mac::PolicyMaker custom_policy) {
  if (config.loops.empty()) throw std::invalid_argument("attach_protocol: no loops");
  const bool custom = static_cast<bool>(custom_policy);
  auto factory = std::make_shared<const mac::ProtocolFactory>(
      spec,
      mac::MacNetwork{config.loops.size(), config.sample_period, loop_sample_periods(config)},
      std::move(custom_policy));
  config.make_node = ProtocolNodeMaker{factory};
  config.make_gateway = ProtocolGatewayMaker{factory, custom, std::make_shared<IdealScheduleCache>()};
  return factory;
}

}  // namespace ncsmac::sim
