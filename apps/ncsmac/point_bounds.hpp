// The lower bounds of docs/bound.md for one network and protocol, as `ncsmac bound` prints
// them and `ncsmac report` divides each point's KPIs by.
#pragma once

#include <map>
#include <optional>
#include <string>

#include "ncsmac/core/step.hpp"
#include "ncsmac/scenario/run_scenario.hpp"
#include "ncsmac/sim/bound_inputs.hpp"
#include "ncsmac/store/result_store.hpp"
#include "ncsmac/theory/scheduling_bound.hpp"

namespace ncsmac::cli {

// The bound on every metric of sim::kBoundMetrics for the scenario's network when
// `deliveries_per_slot` deliveries fit a sampling period.
std::map<sim::BoundMetric, theory::SchedulingBound> network_bounds(const RunScenario& scenario,
                                                                   double deliveries_per_slot,
                                                                   Step max_age);

struct PointBounds {
  double deliveries_per_sample_period = 0;  // the budget c, from the point's protocol
  std::map<sim::BoundMetric, theory::SchedulingBound> by_metric;
};

// The bounds of a stored point, its scenario rebuilt from the store's scenario text, overrides
// and the point's sweep values; nullopt (with the reason in `why_not`) for a point whose
// scenario no longer loads, or whose slots are not the sampling period.
std::optional<PointBounds> stored_point_bounds(const store::ExperimentRecord& experiment,
                                               std::size_t point_id, std::string& why_not);

}  // namespace ncsmac::cli
