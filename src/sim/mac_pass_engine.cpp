#include "ncsmac/sim/mac_pass_engine.hpp"

#include <fmt/format.h>
#include <limits>
#include <vector>

#include "ncsmac/mac/protocol_registry.hpp"
#include "ncsmac/sim/attach_protocol.hpp"
#include "ncsmac/sim/delivery_log.hpp"
#include "ncsmac/sim/loop_replay.hpp"
#include "ncsmac/sim/loop_timing.hpp"
#include "ncsmac/sim/simulator.hpp"

namespace ncsmac::sim {
namespace {
constexpr Step kMacPassMaxSteps = 4'000'000;
}  // namespace

std::string mac_pass_refusal(const SimulationConfig& config) {
  const auto* node = config.make_node.target<ProtocolNodeMaker>();
  const auto* gateway = config.make_gateway.target<ProtocolGatewayMaker>();
  if (node == nullptr || gateway == nullptr || !node->factory || node->factory != gateway->factory) {
    return "the MAC machines are not one attach_protocol's";
  }
  if (gateway->custom_policy) return "the scheduling policy is not a registered one";
  const mac::ProtocolFactory& factory = *gateway->factory;
  if (!mac::is_scheduled(factory.protocol().mechanism)) {
    return fmt::format("{} is random access: its nodes act on their samples, by random draws", factory.protocol().name);
  }
  if (factory.network().loop_count != config.loops.size() ||
      factory.network().sample_period != config.sample_period) {
    return "the MAC machines were made for another network";
  }
  if (!config.traced_loops.empty()) return "a trace is asked for";
  // Loops on grids of their own sample at more than one instant per network period.
  if (!loop_sample_periods(config).empty()) return "a loop samples at a period of its own";
  // The pass keeps every delivery until the replay: about one per slot, 24 bytes each.
  if (config.step_count > kMacPassMaxSteps) {
    return fmt::format("{} steps: the MAC pass keeps its deliveries for at most {} steps",
                       config.step_count, kMacPassMaxSteps);
  }
  for (std::size_t i = 0; i < config.loops.size(); ++i) {
    const LoopSetup& loop = config.loops[i];
    if (loop.system.state_dim() != 1 || loop.system.input_dim() != 1) {
      return fmt::format("loop {} is not scalar", i + 1);
    }
  }
  return {};
}

std::optional<RunResult> simulate_mac_pass(const SimulationConfig& config, std::uint64_t repetition,
                                           const std::atomic<bool>& stop) {
  std::vector<ControllerDelivery> deliveries;
  return simulate_mac_pass(config, repetition, stop, deliveries);
}

std::optional<RunResult> simulate_mac_pass(const SimulationConfig& config, std::uint64_t repetition,
                                           const std::atomic<bool>& stop,
                                           std::vector<ControllerDelivery>& kept) {
  if (!mac_pass_refusal(config).empty()) return std::nullopt;
  DeliveryLog log;
  log.mac_pass = true;
  RunResult result = simulate_events(config, repetition, stop, &log);
  if (log.mac_pass_failed) return std::nullopt;
  // By the step each update comes before; of one loop they stay in the order delivered. The
  // log is in time order, so an update is out of place only among the few delivered within
  // one sampling period: an insertion sort, stable, moves it there in a step or two.
  std::vector<ControllerDelivery>& deliveries = log.deliveries;
  for (std::size_t i = 1; i < deliveries.size(); ++i) {
    const ControllerDelivery d = deliveries[i];
    std::size_t j = i;
    for (; j > 0 && deliveries[j - 1].before_step > d.before_step; --j) deliveries[j] = deliveries[j - 1];
    deliveries[j] = d;
  }
  const Step history = replay_history_steps(log.deliveries, config.loops.size());
  if (history == 0) return std::nullopt;
  std::vector<const ErrorModel*> models;
  models.reserve(log.error_models.size());
  for (const auto& model : log.error_models) models.push_back(model.get());
  if (!replay_loops(config, repetition, log.deliveries, history, models, log.phases, stop, result)) {
    return std::nullopt;
  }
  kept = std::move(log.deliveries);
  return result;
}

}  // namespace ncsmac::sim
