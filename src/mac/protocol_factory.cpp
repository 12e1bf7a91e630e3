#include "ncsmac/mac/protocol_factory.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "ncsmac/core/config_error.hpp"
#include "ncsmac/mac/adra_node.hpp"
#include "ncsmac/mac/aloha_node.hpp"
#include "ncsmac/mac/beacon_schedule_gateway.hpp"
#include "ncsmac/mac/beacon_schedule_node.hpp"
#include "ncsmac/mac/policy_registry.hpp"
#include "ncsmac/mac/polling_gateway.hpp"
#include "ncsmac/mac/polling_node.hpp"
#include "ncsmac/mac/random_access_gateway.hpp"
#include "ncsmac/mac/slotted_aloha_node.hpp"
#include "ncsmac/theory/aoi_formulas.hpp"

namespace ncsmac::mac {
namespace {

// A ModelError on the scenario key protocol.FIELD (the scenario layer adds the file).
[[noreturn]] void fail(const std::string& field, const std::string& problem) {
  throw ModelError("protocol." + field, problem);
}

// ADRA's (δ, p) for N loops when the spec leaves one or both out.
void decide_adra_parameters(ProtocolSpec& spec, int n) {
  if (spec.age_threshold && spec.access_probability) return;
  // ADRA with p = 1 and N ≥ 2 jams (two active nodes collide forever; measured: mean AoI 485
  // on the lab preset at N = 2), so the searches below keep p ≤ 1 − 1/N.
  const double max_p = n >= 2 ? 1.0 - 1.0 / static_cast<double>(n) : 1.0;
  if (spec.age_threshold) {
    // δ given: the p that minimises the formula for that δ (fig. adra plots the mean AoI
    // against δ this way), on a grid of 1000 values in (0, max_p].
    const int theory_delta = std::max(1, *spec.age_threshold - 1);
    double best = std::numeric_limits<double>::infinity();
    double best_p = 1.0;
    for (int k = 1; k <= 1000; ++k) {
      const double p = max_p * k / 1000.0;
      const double aoi = theory::adra_mean_aoi(n, theory_delta, p);
      if (aoi < best) {
        best = aoi;
        best_p = p;
      }
    }
    spec.access_probability = best_p;
    return;
  }
  // The optimum of the ADRA formula with δ ≤ 1.5·N (theory/aoi_formulas.hpp; an unconstrained
  // optimum picks p ≈ 1 and jams). The formula's threshold applies to the AoI at a slot's
  // start, s − ν_ack; AdraNode compares Δ̂ = (s + 1) − ν_ack, hence the + 1
  // (mac/adra_node.hpp).
  theory::AdraOptimum optimum = theory::adra_optimum(n);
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
  spec.age_threshold = optimum.delta + 1;
  if (!spec.access_probability) spec.access_probability = optimum.p;
}

}  // namespace

ProtocolFactory::ProtocolFactory(ProtocolSpec spec, MacNetwork network)
    : ProtocolFactory(std::move(spec), network, PolicyMaker{}) {}

ProtocolFactory::ProtocolFactory(ProtocolSpec spec, MacNetwork network, PolicyMaker custom_policy)
    : spec_(std::move(spec)),
      network_(network),
      protocol_(find_protocol(spec_.name)),
      custom_policy_(std::move(custom_policy)) {
  if (protocol_ == nullptr) {
    fail("name", fmt::format("unknown protocol \"{}\"; allowed: {}", spec_.name,
                             registered_protocol_names()));
  }
  if (network_.loop_count < 1 || network_.loop_count > max_loop_id) {
    throw ModelError("network.loops", fmt::format("{} loops; allowed: 1..{}",
                                                  network_.loop_count, max_loop_id));
  }
  if (network_.sample_period <= 0) {
    throw ModelError("timing.sample_period_ms", "the sample period must be > 0");
  }
  if (!network_.loop_sample_periods.empty()) {
    if (network_.loop_sample_periods.size() != network_.loop_count) {
      throw ModelError("network.sample_periods_ms",
                       fmt::format("{} periods for {} loops; give one per loop or none",
                                   network_.loop_sample_periods.size(), network_.loop_count));
    }
    for (std::size_t i = 0; i < network_.loop_count; ++i) {
      if (network_.loop_sample_periods[i] < network_.sample_period) {
        throw ModelError(fmt::format("network.loop.{}.sample_period_ms", i + 1),
                         fmt::format("{} ns is shorter than the network's period "
                                     "timing.sample_period_ms ({} ns), which must be the shortest",
                                     network_.loop_sample_periods[i], network_.sample_period));
      }
    }
  }
  if (spec_.access_probability &&
      !(*spec_.access_probability >= 0.0 && *spec_.access_probability <= 1.0)) {
    fail("access_probability", fmt::format("{} is not in [0, 1]", *spec_.access_probability));
  }
  if (spec_.age_threshold && *spec_.age_threshold < 1) {
    fail("age_threshold", fmt::format("{} is below 1", *spec_.age_threshold));
  }
  if (spec_.frame_length_slots < 1 || spec_.frame_length_slots > max_frame_length_slots) {
    fail("frame_length_slots", fmt::format("{} is not in 1..{}", spec_.frame_length_slots,
                                           max_frame_length_slots));
  }
  if (spec_.slot_duration < kMicrosecond || spec_.slot_duration % kMicrosecond != 0) {
    fail("slot_ms", "a slot must be a whole number of microseconds, at least 1 us");
  }
  if (spec_.poll_timeout <= 0) fail("poll_timeout_ms", "must be > 0");
  if (spec_.reliability_window <= 0) fail("reliability_window_ms", "must be > 0");

  if (!is_scheduled(protocol_->mechanism)) {
    if (custom_policy_ || spec_.policy) {
      fail("policy", fmt::format("\"{}\" is random access and has no scheduling policy; a policy "
                                 "applies to the beacon schedule and polling protocols",
                                 protocol_->name));
    }
  } else if (custom_policy_) {
    spec_.policy = std::string(make_policy()->name());
  } else {
    if (!spec_.policy) spec_.policy = std::string(protocol_->policy);
    if (find_policy(*spec_.policy) == nullptr) {
      fail("policy", fmt::format("unknown scheduling policy \"{}\"; allowed: {}", *spec_.policy,
                                 registered_policy_names()));
    }
  }

  const int n = static_cast<int>(network_.loop_count);
  switch (protocol_->mechanism) {
    case Mechanism::slotted_aloha:
      if (!spec_.access_probability) spec_.access_probability = theory::slotted_aloha_optimal_p(n);
      break;
    case Mechanism::adra:
      decide_adra_parameters(spec_, n);
      break;
    case Mechanism::pure_aloha:
    case Mechanism::beacon_schedule:
    case Mechanism::polling:
      break;
  }
}

std::unique_ptr<SchedulingPolicy> ProtocolFactory::make_policy() const {
  if (custom_policy_) {
    std::unique_ptr<SchedulingPolicy> policy = custom_policy_();
    if (!policy) throw std::logic_error("ProtocolFactory: the custom policy maker made no policy");
    return policy;
  }
  return find_policy(*spec_.policy)->make(spec_.metric);
}

bool ProtocolFactory::needs_error_models() const {
  return is_scheduled(protocol_->mechanism) && make_policy()->needs_error_models();
}

std::unique_ptr<GatewayMac> ProtocolFactory::make_gateway(
    std::vector<const ErrorModel*> error_models) const {
  const auto loop_count = static_cast<LoopId>(network_.loop_count);
  switch (protocol_->mechanism) {
    case Mechanism::pure_aloha:
      return std::make_unique<RandomAccessGateway>(aloha_gateway_config(loop_count));
    case Mechanism::slotted_aloha:
    case Mechanism::adra: {
      RandomAccessGatewayConfig gateway = protocol_->mechanism == Mechanism::adra
                                              ? adra_gateway_config(loop_count)
                                              : slotted_aloha_gateway_config(loop_count);
      gateway.frame_length_slots = spec_.frame_length_slots;
      gateway.slot_duration = spec_.slot_duration;
      return std::make_unique<RandomAccessGateway>(gateway);
    }
    case Mechanism::beacon_schedule: {
      BeaconScheduleGatewayConfig gateway;
      gateway.frame_length_slots = spec_.frame_length_slots;
      gateway.slot_duration = spec_.slot_duration;
      gateway.sample_period = network_.sample_period;
      gateway.loop_sample_periods = network_.loop_sample_periods;
      gateway.reliability_window = spec_.reliability_window;
      gateway.policy = make_policy();
      return std::make_unique<BeaconScheduleGateway>(gateway, network_.loop_count,
                                                     std::move(error_models));
    }
    case Mechanism::polling: {
      PollingGatewayConfig gateway;
      gateway.policy = make_policy();
      gateway.poll_timeout = spec_.poll_timeout;
      gateway.reliability_window = spec_.reliability_window;
      gateway.loop_sample_periods = network_.loop_sample_periods;
      return std::make_unique<PollingGateway>(gateway, network_.loop_count, network_.sample_period,
                                              std::move(error_models));
    }
  }
  throw std::logic_error("ProtocolFactory: unknown mechanism");
}

std::unique_ptr<NodeMac> ProtocolFactory::make_node(LoopId loop, RandomStream random) const {
  if (loop == no_loop || loop > network_.loop_count) {
    throw std::invalid_argument(
        fmt::format("ProtocolFactory: loop {} is not in 1..{}", loop, network_.loop_count));
  }
  const std::size_t n = network_.loop_count;
  switch (protocol_->mechanism) {
    case Mechanism::pure_aloha:
      return std::make_unique<AlohaNode>(loop);  // no buffer: the queue does not apply
    case Mechanism::slotted_aloha:
      return std::make_unique<SlottedAlohaNode>(
          loop, SlottedAlohaNodeConfig{*spec_.access_probability, spec_.queue}, random);
    case Mechanism::adra: {
      AdraNodeConfig node;
      node.age_threshold_delta = *spec_.age_threshold;
      node.access_probability = *spec_.access_probability;
      node.queue_discipline = spec_.queue;
      // Staggered ages: loop i starts as if its last acknowledged update were
      // (i − 1)·δ/N periods older, so the nodes do not all reach δ in the same slot.
      if (spec_.stagger_initial_ages) {
        node.initial_age_offset_steps =
            static_cast<Step>((static_cast<std::size_t>(loop - 1) *
                               static_cast<std::size_t>(node.age_threshold_delta)) /
                              n);
      }
      return std::make_unique<AdraNode>(loop, node, random);
    }
    case Mechanism::beacon_schedule: {
      BeaconScheduleNodeConfig node;
      // The nodes' own round-robin count only for the registered round robin.
      node.round_robin_loop_count = !custom_policy_ && *spec_.policy == "round_robin" ? n : 0;
      node.queue = spec_.queue;
      return std::make_unique<BeaconScheduleNode>(loop, node);
    }
    case Mechanism::polling:
      return std::make_unique<PollingNode>(loop);
  }
  throw std::logic_error("ProtocolFactory: unknown mechanism");
}

}  // namespace ncsmac::mac
