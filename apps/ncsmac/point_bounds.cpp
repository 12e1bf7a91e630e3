#include "point_bounds.hpp"

#include <exception>
#include <fmt/format.h>

#include "ncsmac/scenario/sweep.hpp"

namespace ncsmac::cli {

std::map<sim::BoundMetric, theory::SchedulingBound> network_bounds(
    const RunScenario& scenario, double deliveries_per_slot, Step max_age,
    std::span<const sim::BoundMetric> metrics) {
  std::map<sim::BoundMetric, theory::SchedulingBound> bounds;
  for (const sim::BoundMetric metric : metrics) {
    bounds[metric] = theory::scheduling_lower_bound(
        sim::bound_loops(scenario.simulation, metric, max_age), deliveries_per_slot);
  }
  return bounds;
}

std::string network_label(const SweepPoint& point) {
  std::string label;
  for (const SweepParameter& parameter : point.parameters) {
    if (parameter.key.starts_with("protocol.")) continue;
    label += fmt::format("{}{}={}", label.empty() ? "" : " ", parameter.key, parameter.value_label);
  }
  return label;
}

StoredPointBounds::StoredPointBounds(const store::ExperimentRecord& experiment)
    : experiment_(experiment) {
  try {
    sweep_ = load_sweep_text(experiment.scenario_text, experiment.file, experiment.overrides);
  } catch (const std::exception& e) {
    sweep_error_ = e.what();
  }
}

std::optional<PointBounds> StoredPointBounds::of(std::size_t point_id, std::string& why_not) {
  // Ages up to 2000 sampling periods (20 s at 100 Hz): loops left that long unserved are rare
  // in a schedule worth comparing, and a shorter table only lowers the bound (docs/bound.md).
  constexpr Step kMaxAge = 2000;
  if (!sweep_) {
    why_not = sweep_error_;
    return std::nullopt;
  }
  if (point_id >= sweep_->points.size()) {
    why_not = fmt::format("point {} is not in the stored scenario's sweep", point_id);
    return std::nullopt;
  }
  try {
    const SweepPoint& point = sweep_->points[point_id];
    std::vector<std::string> overrides = experiment_.overrides;
    for (const std::string& assignment : point.assignments()) overrides.push_back(assignment);
    const RunScenario scenario =
        load_run_scenario_text(experiment_.scenario_text, experiment_.file, overrides);
    const double budget = sim::deliveries_per_sample_period(scenario.simulation, scenario.protocol);
    const std::string network = fmt::format("{} budget={}", network_label(point), budget);
    if (const auto known = by_network_.find(network); known != by_network_.end()) {
      return known->second;
    }
    PointBounds bounds;
    bounds.deliveries_per_sample_period = budget;
    bounds.by_metric = network_bounds(scenario, budget, kMaxAge, kMetrics);
    by_network_.emplace(network, bounds);
    return bounds;
  } catch (const std::exception& e) {
    why_not = e.what();
    return std::nullopt;
  }
}

}  // namespace ncsmac::cli
