// What theory::scheduling_lower_bound (docs/bound.md) needs to know of a simulated network:
// for each loop the metric in a slot at age Δ = 1..K, from its class's error model (paper eqs.
// MSEage and normalizedMSE), and the best probability that one of its attempts delivers (its
// uplink: 1 − loss, or for a Gilbert–Elliott link 1 − the lower of its two states' losses, so
// that the bound stays valid for a scheduler that knows the channel's state; losses of beacons
// and polls are left out, which can only lower the bound).
#pragma once

#include <vector>

#include "ncsmac/core/step.hpp"
#include "ncsmac/sim/simulation_config.hpp"
#include "ncsmac/theory/scheduling_bound.hpp"

namespace ncsmac::sim {

enum class BoundMetric {
  mse,   // MSE(Δ), the KPI mean_mse
  nmse,  // nMSE(Δ), the KPI mean_nmse
};

// "mse", "nmse".
const char* name(BoundMetric metric);

// One entry per loop of `config`, tables for ages 1..max_age (shorter where the metric stops
// being finite: an unstable loop's MSE overflows a double). The bound assumes one slot per
// sampling period; the caller checks that its protocol's slot is config.sample_period.
// max_age ≥ 1 (std::invalid_argument).
std::vector<theory::BoundLoop> bound_loops(const SimulationConfig& config, BoundMetric metric,
                                           Step max_age);

}  // namespace ncsmac::sim
