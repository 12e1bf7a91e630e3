#include "point_bounds.hpp"

#include <exception>
#include <fmt/format.h>

#include "ncsmac/scenario/sweep.hpp"

namespace ncsmac::cli {

std::map<sim::BoundMetric, theory::SchedulingBound> network_bounds(const RunScenario& scenario,
                                                                   double deliveries_per_slot,
                                                                   Step max_age) {
  std::map<sim::BoundMetric, theory::SchedulingBound> bounds;
  for (const sim::BoundMetric metric : sim::kBoundMetrics) {
    bounds[metric] = theory::scheduling_lower_bound(
        sim::bound_loops(scenario.simulation, metric, max_age), deliveries_per_slot);
  }
  return bounds;
}

std::optional<PointBounds> stored_point_bounds(const store::ExperimentRecord& experiment,
                                               std::size_t point_id, std::string& why_not) {
  // Ages up to 2000 sampling periods (20 s at 100 Hz): loops left that long unserved are rare
  // in a schedule worth comparing, and a shorter table only lowers the bound (docs/bound.md).
  constexpr Step kMaxAge = 2000;
  try {
    const Sweep sweep = load_sweep_text(experiment.scenario_text, experiment.file, experiment.overrides);
    if (point_id >= sweep.points.size()) {
      why_not = fmt::format("point {} is not in the stored scenario's sweep", point_id);
      return std::nullopt;
    }
    std::vector<std::string> overrides = experiment.overrides;
    for (const std::string& assignment : sweep.points[point_id].assignments()) {
      overrides.push_back(assignment);
    }
    const RunScenario scenario =
        load_run_scenario_text(experiment.scenario_text, experiment.file, overrides);
    PointBounds bounds;
    bounds.deliveries_per_sample_period =
        sim::deliveries_per_sample_period(scenario.simulation, scenario.protocol);
    bounds.by_metric = network_bounds(scenario, bounds.deliveries_per_sample_period, kMaxAge);
    return bounds;
  } catch (const std::exception& e) {
    why_not = e.what();
    return std::nullopt;
  }
}

}  // namespace ncsmac::cli
