#include "ncsmac/sim/bound_inputs.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "ncsmac/control/error_model.hpp"

namespace ncsmac::sim {
namespace {

double best_success_probability(const medium::LinkModel& link) {
  if (link.gilbert_elliott) {
    return 1.0 - std::min(link.gilbert_elliott->loss_good, link.gilbert_elliott->loss_bad);
  }
  return 1.0 - link.loss_probability;
}

}  // namespace

const char* name(BoundMetric metric) {
  switch (metric) {
    case BoundMetric::mse:
      return "mse";
    case BoundMetric::nmse:
      return "nmse";
  }
  return "?";
}

std::vector<theory::BoundLoop> bound_loops(const SimulationConfig& config, BoundMetric metric,
                                           Step max_age) {
  if (max_age < 1) throw std::invalid_argument("bound_loops: max_age must be >= 1");
  std::vector<theory::BoundLoop> loops;
  loops.reserve(config.loops.size());
  for (const LoopSetup& loop : config.loops) {
    const ErrorModel errors(loop.system.A(), loop.system.sigma());
    theory::BoundLoop entry;
    entry.success_probability =
        best_success_probability(loop.uplink.value_or(config.medium.default_link));
    for (Step age = 1; age <= max_age; ++age) {
      const double value = metric == BoundMetric::mse ? errors.mse(age) : errors.nmse(age);
      if (!std::isfinite(value)) break;
      entry.metric_by_age.push_back(value);
    }
    loops.push_back(std::move(entry));
  }
  return loops;
}

}  // namespace ncsmac::sim
