// What theory::scheduling_lower_bound (docs/bound.md) needs to know of a simulated network:
// for each loop the metric in a slot at age Δ = 1..K, from its class's error model (paper eqs.
// MSEage and normalizedMSE; the control cost and LQG cost of docs/control.md), and the best probability that one of its attempts delivers (its
// uplink: 1 − loss, or for a Gilbert–Elliott link 1 − the lower of its two states' losses, so
// that the bound stays valid for a scheduler that knows the channel's state; losses of beacons
// and polls are left out, which can only lower the bound).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ncsmac/core/step.hpp"
#include "ncsmac/mac/protocol_spec.hpp"
#include "ncsmac/sim/simulation_config.hpp"
#include "ncsmac/theory/scheduling_bound.hpp"

namespace ncsmac::sim {

enum class BoundMetric {
  mse,           // MSE(Δ), the KPI mean_mse
  nmse,          // nMSE(Δ), the KPI mean_nmse
  control_cost,  // C(Δ) = tr(M Σ(Δ)): the LQG stage cost above full information
  lqg_cost,      // tr(P Σ) + C(Δ): the whole LQG stage cost, the KPI mean_lqg_cost
};

// "mse", "nmse", "control_cost", "lqg_cost".
const char* name(BoundMetric metric);

// Every metric, in the order above.
inline constexpr std::array<BoundMetric, 4> kBoundMetrics = {
    BoundMetric::mse, BoundMetric::nmse, BoundMetric::control_cost, BoundMetric::lqg_cost};

// The metric of that name; nullopt for any other.
std::optional<BoundMetric> bound_metric_named(std::string_view metric_name);
// "\"mse\", \"nmse\", \"control_cost\", \"lqg_cost\"", for error messages.
std::string bound_metric_names();

// One entry per loop of `config`, tables for ages 1..max_age (shorter where the metric stops
// being finite: an unstable loop's MSE overflows a double). The bound assumes one slot per
// sampling period; the caller checks that its protocol's slot is config.sample_period.
// max_age ≥ 1 (std::invalid_argument).
// The deliveries that fit one sampling period under `protocol`, the budget c of docs/bound.md
// (theory::scheduling_lower_bound's attempts_per_slot, the slot being the sampling period):
// - slotted mechanisms (beacon schedule, slotted ALOHA, ADRA) carry at most one data frame a
//   slot: T_s / slot;
// - polling needs a poll, the gateway's turnaround and the answer per delivery, pure ALOHA a
//   data frame: T_s over that time (for the loop with the shortest data frame). Processing
//   and the medium's other delays are left out, which can only make c larger and the bound
//   lower, so it stays valid.
double deliveries_per_sample_period(const SimulationConfig& config,
                                    const mac::ProtocolSpec& protocol);

std::vector<theory::BoundLoop> bound_loops(const SimulationConfig& config, BoundMetric metric,
                                           Step max_age);

}  // namespace ncsmac::sim
