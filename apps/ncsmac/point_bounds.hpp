// The lower bounds of docs/bound.md for one network and protocol, as `ncsmac bound` prints
// them and `ncsmac report` divides each point's KPIs by.
#pragma once

#include <array>
#include <map>
#include <optional>
#include <span>
#include <string>

#include "ncsmac/core/step.hpp"
#include "ncsmac/scenario/run_scenario.hpp"
#include "ncsmac/scenario/sweep.hpp"
#include "ncsmac/sim/bound_inputs.hpp"
#include "ncsmac/store/result_store.hpp"
#include "ncsmac/theory/scheduling_bound.hpp"

namespace ncsmac::cli {

// The bound on each of `metrics` for the scenario's network when `deliveries_per_slot`
// deliveries fit a sampling period.
std::map<sim::BoundMetric, theory::SchedulingBound> network_bounds(
    const RunScenario& scenario, double deliveries_per_slot, Step max_age,
    std::span<const sim::BoundMetric> metrics = sim::kBoundMetrics);

// The point's label without its protocol.* parameters: the bound depends on the network only
// (and, through the budget, on the protocol's mechanism and slot).
std::string network_label(const SweepPoint& point);

struct PointBounds {
  double deliveries_per_sample_period = 0;  // the budget c, from the point's protocol
  std::map<sim::BoundMetric, theory::SchedulingBound> by_metric;
};

// The bounds on the MSE, nMSE and LQG cost (the KPIs mean_mse, mean_nmse, mean_lqg_cost) of the
// stored points of one experiment, each point's scenario rebuilt from the store's scenario
// text, overrides and the point's sweep values. Points that differ only in protocol.* keys and
// share a budget share one computation.
class StoredPointBounds {
 public:
  static constexpr std::array<sim::BoundMetric, 3> kMetrics = {
      sim::BoundMetric::mse, sim::BoundMetric::nmse, sim::BoundMetric::lqg_cost};

  explicit StoredPointBounds(const store::ExperimentRecord& experiment);
  // nullopt (with the reason in `why_not`) for a point whose scenario no longer loads.
  std::optional<PointBounds> of(std::size_t point_id, std::string& why_not);

 private:
  const store::ExperimentRecord& experiment_;
  std::optional<Sweep> sweep_;
  std::string sweep_error_;
  std::map<std::string, PointBounds> by_network_;
};

}  // namespace ncsmac::cli
