#include "ncsmac/sim/bound_inputs.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "ncsmac/control/error_model.hpp"
#include "ncsmac/mac/protocol_registry.hpp"
#include "ncsmac/mac/wire_format.hpp"
#include "ncsmac/medium/medium.hpp"

namespace ncsmac::sim {
namespace {

double best_success_probability(const medium::LinkModel& link) {
  if (link.gilbert_elliott) {
    return 1.0 - std::min(link.gilbert_elliott->loss_good, link.gilbert_elliott->loss_bad);
  }
  return 1.0 - link.loss_probability;
}

// f(1..K) of `metric` for the loop, K ≤ max_age: the table stops where the metric stops being
// finite.
std::vector<double> metric_table(const LoopSetup& loop, BoundMetric metric, Step max_age) {
  const ErrorModel errors(loop.system.A(), loop.system.sigma(), loop.design.control_cost_weight);
  // tr(P Σ): the stage cost that full information leaves (docs/control.md).
  const double full_information_cost = (loop.design.P * loop.system.sigma()).trace();
  const auto metric_at = [&](Step age) {
    switch (metric) {
      case BoundMetric::mse:
        return errors.mse(age);
      case BoundMetric::nmse:
        return errors.nmse(age);
      case BoundMetric::control_cost:
        return errors.control_cost(age);
      case BoundMetric::lqg_cost:
        return full_information_cost + errors.control_cost(age);
    }
    return errors.mse(age);
  };
  std::vector<double> table;
  for (Step age = 1; age <= max_age; ++age) {
    const double value = metric_at(age);
    if (!std::isfinite(value)) break;
    table.push_back(value);
  }
  return table;
}

}  // namespace

const char* name(BoundMetric metric) {
  switch (metric) {
    case BoundMetric::mse:
      return "mse";
    case BoundMetric::nmse:
      return "nmse";
    case BoundMetric::control_cost:
      return "control_cost";
    case BoundMetric::lqg_cost:
      return "lqg_cost";
  }
  return "?";
}

std::optional<BoundMetric> bound_metric_named(std::string_view metric_name) {
  for (const BoundMetric metric : kBoundMetrics) {
    if (metric_name == name(metric)) return metric;
  }
  return std::nullopt;
}

std::string bound_metric_names() {
  std::string names;
  for (const BoundMetric metric : kBoundMetrics) {
    names += (names.empty() ? "\"" : ", \"") + std::string(name(metric)) + "\"";
  }
  return names;
}

double deliveries_per_sample_period(const SimulationConfig& config,
                                    const mac::ProtocolSpec& protocol) {
  const mac::ProtocolInfo* info = mac::find_protocol(protocol.name);
  if (info == nullptr) {
    throw std::invalid_argument("deliveries_per_sample_period: unknown protocol " + protocol.name);
  }
  const auto period = static_cast<double>(config.sample_period);
  if (info->mechanism != mac::Mechanism::polling && info->mechanism != mac::Mechanism::pure_aloha) {
    return period / static_cast<double>(protocol.slot_duration);
  }
  const medium::Medium medium(config.medium, 1, 0);
  DurationNs shortest_data = 0;
  for (const LoopSetup& loop : config.loops) {
    mac::Data data;
    data.loop_id = 1;
    data.state.resize(static_cast<std::size_t>(loop.system.A().rows()));
    const DurationNs airtime =
        config.data_airtime.value_or(medium.airtime(mac::encoded_size(mac::Frame{{}, data})));
    shortest_data = shortest_data == 0 ? airtime : std::min(shortest_data, airtime);
  }
  DurationNs per_delivery = shortest_data;
  if (info->mechanism == mac::Mechanism::polling) {
    const mac::Poll poll{1};
    // The answer starts a turnaround after the poll ends at the earliest: the gateway, half
    // duplex, hears nothing sooner (medium.hpp).
    per_delivery += config.control_airtime.value_or(medium.airtime(mac::encoded_size(mac::Frame{{}, poll}))) +
                    config.medium.turnaround_ns;
  }
  return period / static_cast<double>(per_delivery);
}

std::vector<theory::BoundLoop> bound_loops(const SimulationConfig& config, BoundMetric metric,
                                           Step max_age) {
  if (max_age < 1) throw std::invalid_argument("bound_loops: max_age must be >= 1");
  std::vector<theory::BoundLoop> loops;
  loops.reserve(config.loops.size());
  // Loops of one model (a class's loops differ only in their links) share their table; the
  // search looks at the few models made last, as the simulator's does, so that N distinct
  // loops cost O(N).
  struct SharedTable {
    const LoopSetup* model;
    std::vector<double> table;
  };
  std::vector<SharedTable> tables;
  const auto same_model = [](const LoopSetup& a, const LoopSetup& b) {
    return same_matrix(a.system.A(), b.system.A()) &&
           same_matrix(a.system.sigma(), b.system.sigma()) && same_matrix(a.design.P, b.design.P) &&
           same_matrix(a.design.control_cost_weight, b.design.control_cost_weight);
  };
  constexpr std::size_t kRecent = 8;
  for (const LoopSetup& loop : config.loops) {
    const auto recent = tables.size() > kRecent
                            ? tables.end() - static_cast<std::ptrdiff_t>(kRecent)
                            : tables.begin();
    auto table = std::find_if(recent, tables.end(),
                              [&](const SharedTable& t) { return same_model(*t.model, loop); });
    if (table == tables.end()) {
      tables.push_back({&loop, metric_table(loop, metric, max_age)});
      table = tables.end() - 1;
    }
    theory::BoundLoop entry;
    entry.success_probability =
        best_success_probability(loop.uplink.value_or(config.medium.default_link));
    entry.metric_by_age = table->table;
    // T_i in slots of the network's period (docs/bound.md: per-loop periods).
    entry.period_in_slots =
        static_cast<double>(loop.sample_period.value_or(config.sample_period)) /
        static_cast<double>(config.sample_period);
    loops.push_back(std::move(entry));
  }
  return loops;
}

}  // namespace ncsmac::sim
