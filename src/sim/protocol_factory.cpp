#include "ncsmac/sim/protocol_factory.hpp"

#include <cmath>
#include <limits>
#include <fmt/format.h>
#include <stdexcept>

#include "ncsmac/mac/adra_node.hpp"
#include "ncsmac/mac/aloha_node.hpp"
#include "ncsmac/mac/beacon_schedule_gateway.hpp"
#include "ncsmac/mac/beacon_schedule_node.hpp"
#include "ncsmac/mac/polling_gateway.hpp"
#include "ncsmac/mac/polling_node.hpp"
#include "ncsmac/mac/random_access_gateway.hpp"
#include "ncsmac/mac/slotted_aloha_node.hpp"
#include "ncsmac/theory/aoi_formulas.hpp"

namespace ncsmac::sim {
namespace {

mac::QueueDiscipline discipline(Queueing queue) {
  return queue == Queueing::lcfs ? mac::QueueDiscipline::lcfs : mac::QueueDiscipline::fcfs;
}

mac::RankingMetric ranking_metric(ErrorMetric metric) {
  switch (metric) {
    case ErrorMetric::nmse:
      return mac::RankingMetric::nmse;
    case ErrorMetric::mse:
      return mac::RankingMetric::mse;
    case ErrorMetric::age:
      return mac::RankingMetric::age;
  }
  return mac::RankingMetric::nmse;
}

}  // namespace

AdraParameters adra_parameters(const ProtocolSpec& spec, std::size_t loop_count) {
  const int n = static_cast<int>(loop_count);
  AdraParameters parameters;
  if (spec.age_threshold && spec.access_probability) {
    parameters.age_threshold = *spec.age_threshold;
    parameters.access_probability = *spec.access_probability;
    return parameters;
  }
  // ADRA with p = 1 and N ≥ 2 jams (two active nodes collide forever; measured: mean AoI 485
  // on the lab preset at N = 2), so the searches below keep p ≤ 1 − 1/N.
  const double max_p = n >= 2 ? 1.0 - 1.0 / static_cast<double>(n) : 1.0;
  if (spec.age_threshold) {
    // δ given: the p that minimises the formula for that δ (fig. adra plots the mean AoI
    // against δ this way), on a grid of 1000 values in (0, max_p].
    const int theory_delta = std::max(1, *spec.age_threshold - 1);
    parameters.age_threshold = *spec.age_threshold;
    double best = std::numeric_limits<double>::infinity();
    for (int k = 1; k <= 1000; ++k) {
      const double p = max_p * k / 1000.0;
      const double aoi = theory::adra_mean_aoi(std::max(n, 1), theory_delta, p);
      if (aoi < best) {
        best = aoi;
        parameters.access_probability = p;
      }
    }
    return parameters;
  }
  // The optimum of the ADRA formula with δ ≤ 1.5·N (theory/aoi_formulas.hpp; an unconstrained
  // optimum picks p ≈ 1 and jams). The formula's threshold applies to the AoI at a slot's
  // start, s − ν_ack; AdraNode compares Δ̂ = (s + 1) − ν_ack, hence the + 1
  // (mac/adra_node.hpp).
  theory::AdraOptimum optimum = theory::adra_optimum(std::max(n, 1));
  // For N = 2 that optimum is p = 1; the cap p ≤ 1 − 1/N leaves N ≥ 3 untouched (their optima
  // lie below it) and gives N = 2 a mean AoI of 3.6 against slotted ALOHA's 4.2.
  if (n >= 2 && optimum.p > max_p) {
    optimum.mean_aoi = std::numeric_limits<double>::infinity();
    for (int delta = 1; delta <= (3 * n) / 2; ++delta) {
      for (int k = 1; k <= 1000; ++k) {
        const double p = max_p * k / 1000.0;
        const double aoi = theory::adra_mean_aoi(n, delta, p);
        if (aoi < optimum.mean_aoi) optimum = theory::AdraOptimum{delta, p, aoi};
      }
    }
  }
  parameters.age_threshold = optimum.delta + 1;
  parameters.access_probability = spec.access_probability.value_or(optimum.p);
  return parameters;
}

void attach_protocol(const ProtocolSpec& spec, SimulationConfig& config) {
  const std::size_t n = config.loops.size();
  if (n == 0) throw std::invalid_argument("attach_protocol: no loops");
  if (spec.access_probability && !(*spec.access_probability >= 0.0 && *spec.access_probability <= 1.0)) {
    throw std::invalid_argument(
        fmt::format("attach_protocol: access probability {} is not in [0, 1]", *spec.access_probability));
  }
  if (spec.age_threshold && *spec.age_threshold < 1) {
    throw std::invalid_argument("attach_protocol: the age threshold must be >= 1");
  }
  if (spec.frame_length_slots < 1 || spec.slot_duration <= 0 || spec.poll_timeout <= 0 ||
      spec.reliability_window <= 0) {
    throw std::invalid_argument(
        "attach_protocol: frame length, slot duration, poll timeout and reliability window must "
        "be positive");
  }
  const auto loop_count = static_cast<mac::LoopId>(n);
  const mac::QueueDiscipline queue = discipline(spec.queue);
  switch (spec.name) {
    case ProtocolName::aloha:
      config.make_node = [](mac::LoopId loop, RandomStream) {
        return std::make_unique<mac::AlohaNode>(loop);  // no buffer: the queue does not apply
      };
      config.make_gateway = [loop_count](const GatewayContext&, RandomStream) {
        return std::make_unique<mac::RandomAccessGateway>(mac::aloha_gateway_config(loop_count));
      };
      return;
    case ProtocolName::slotted_aloha:
    case ProtocolName::adra: {
      mac::RandomAccessGatewayConfig gateway = spec.name == ProtocolName::adra
                                                   ? mac::adra_gateway_config(loop_count)
                                                   : mac::slotted_aloha_gateway_config(loop_count);
      gateway.frame_length_slots = spec.frame_length_slots;
      gateway.slot_duration = spec.slot_duration;
      config.make_gateway = [gateway](const GatewayContext&, RandomStream) {
        return std::make_unique<mac::RandomAccessGateway>(gateway);
      };
      if (spec.name == ProtocolName::slotted_aloha) {
        const double p = spec.access_probability.value_or(1.0 / static_cast<double>(n));
        config.make_node = [p, queue](mac::LoopId loop, RandomStream rng) {
          return std::make_unique<mac::SlottedAlohaNode>(loop, mac::SlottedAlohaNodeConfig{p, queue},
                                                         rng);
        };
        return;
      }
      const AdraParameters adra = adra_parameters(spec, n);
      const bool stagger = spec.stagger_initial_ages;
      config.make_node = [adra, queue, stagger, n](mac::LoopId loop, RandomStream rng) {
        mac::AdraNodeConfig node;
        node.age_threshold_delta = adra.age_threshold;
        node.access_probability = adra.access_probability;
        node.queue_discipline = queue;
        // Staggered ages: loop i starts as if its last acknowledged update were
        // (i − 1)·δ/N periods older, so the nodes do not all reach δ in the same slot.
        if (stagger) {
          node.initial_age_offset_steps = static_cast<Step>(
              (static_cast<std::size_t>(loop - 1) * static_cast<std::size_t>(adra.age_threshold)) / n);
        }
        return std::make_unique<mac::AdraNode>(loop, node, rng);
      };
      return;
    }
    case ProtocolName::round_robin:
    case ProtocolName::mef: {
      mac::BeaconScheduleGatewayConfig gateway;
      gateway.frame_length_slots = spec.frame_length_slots;
      gateway.slot_duration = spec.slot_duration;
      gateway.sample_period = config.sample_period;
      gateway.reliability_window = spec.reliability_window;
      if (spec.name == ProtocolName::mef) {
        gateway.schedule = mac::RankedSchedule{mac::mef(ranking_metric(spec.metric))};
      }
      config.make_gateway = [gateway](const GatewayContext& context, RandomStream) {
        return std::make_unique<mac::BeaconScheduleGateway>(gateway, context.loop_count,
                                                            context.error_models);
      };
      mac::BeaconScheduleNodeConfig node;
      node.round_robin_loop_count = spec.name == ProtocolName::round_robin ? n : 0;
      node.queue = queue;
      config.make_node = [node](mac::LoopId loop, RandomStream) {
        return std::make_unique<mac::BeaconScheduleNode>(loop, node);
      };
      return;
    }
    case ProtocolName::wifresh:
    case ProtocolName::pmef: {
      mac::PollingGatewayConfig gateway;
      gateway.policy = spec.name == ProtocolName::wifresh ? mac::wifresh()
                                                          : mac::pmef(ranking_metric(spec.metric));
      gateway.poll_timeout = spec.poll_timeout;
      gateway.reliability_window = spec.reliability_window;
      config.make_gateway = [gateway](const GatewayContext& context, RandomStream) {
        return std::make_unique<mac::PollingGateway>(gateway, context.loop_count,
                                                     context.sample_period, context.error_models);
      };
      config.make_node = [](mac::LoopId loop, RandomStream) {
        return std::make_unique<mac::PollingNode>(loop);
      };
      return;
    }
  }
  throw std::invalid_argument("attach_protocol: unknown protocol");
}

}  // namespace ncsmac::sim
