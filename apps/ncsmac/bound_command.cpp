#include "bound_command.hpp"

#include <fmt/format.h>

#include <iostream>
#include <map>
#include <set>
#include <memory>
#include <nlohmann/json.hpp>

#include "json_number.hpp"
#include "point_bounds.hpp"
#include "ncsmac/core/config_error.hpp"
#include "ncsmac/scenario/run_scenario.hpp"
#include "ncsmac/scenario/sweep.hpp"
#include "ncsmac/sim/bound_inputs.hpp"
#include "ncsmac/theory/scheduling_bound.hpp"

namespace ncsmac::cli {
namespace {

struct BoundOptions {
  std::string file;
  std::vector<std::string> overrides;
  bool json = false;
  Step max_age = 10'000;
  double attempts_per_slot = 1.0;
};

struct PointBound {
  std::string label;
  std::size_t loops = 0;
  std::vector<std::string> classes;
  std::map<std::string, theory::SchedulingBound> by_metric;
};

PointBound bound_of_point(const BoundOptions& options, const SweepPoint& point) {
  std::vector<std::string> overrides = options.overrides;
  for (const std::string& assignment : point.assignments()) overrides.push_back(assignment);
  const RunScenario scenario = load_run_scenario(options.file, overrides);
  if (scenario.protocol.slot_duration != scenario.simulation.sample_period) {
    throw ConfigError(options.file, "protocol.slot_ms",
                      "the bound assumes one slot per sampling period (timing.sample_period_ms)");
  }
  PointBound result;
  result.label = point.label;
  result.loops = scenario.simulation.loops.size();
  result.classes = scenario.loop_classes;
  for (const auto& [metric, bound] :
       network_bounds(scenario, options.attempts_per_slot, options.max_age)) {
    result.by_metric[sim::name(metric)] = bound;
  }
  return result;
}

void run_bound(const BoundOptions& options) {
  const Sweep sweep = load_sweep(options.file, options.overrides);
  std::vector<PointBound> points;
  std::set<std::string> seen;
  for (const SweepPoint& point : sweep.points) {
    const std::string label = network_label(point);
    if (!seen.insert(label).second) continue;  // the same network under another protocol
    points.push_back(bound_of_point(options, point));
    points.back().label = label;
  }
  if (options.json) {
    nlohmann::json rows = nlohmann::json::array();
    for (const PointBound& p : points) {
      nlohmann::json metrics = nlohmann::json::object();
      for (const auto& [metric, bound] : p.by_metric) {
        metrics[metric] = {{"bound", number_json(bound.value)},
                           {"price", number_json(bound.price)},
                           {"attempts_per_slot", number_json(bound.attempts_per_slot)},
                           {"delivery_rates", bound.delivery_rates}};
      }
      rows.push_back({{"point", p.label}, {"loops", p.loops}, {"classes", p.classes},
                      {"metrics", metrics}});
    }
    std::cout << nlohmann::json{{"file", options.file}, {"points", rows}}.dump(2) << '\n';
    return;
  }
  std::cout << fmt::format("lower bounds on the network-mean metric, any scheduler (docs/bound.md): {}\n",
                           options.file);
  std::cout << fmt::format("{:<40} {:>6} {:>14} {:>14} {:>14} {:>14}\n", "point", "loops", "MSE",
                           "nMSE", "control cost", "LQG cost");
  for (const PointBound& p : points) {
    std::cout << fmt::format("{:<40} {:>6}", p.label.empty() ? "-" : p.label, p.loops);
    for (const sim::BoundMetric metric : sim::kBoundMetrics) {
      std::cout << fmt::format(" {:>14.6g}", p.by_metric.at(sim::name(metric)).value);
    }
    std::cout << '\n';
  }
}

}  // namespace

void add_bound_command(CLI::App& app) {
  auto options = std::make_shared<BoundOptions>();
  CLI::App* bound = app.add_subcommand(
      "bound", "Lower bounds on the network-mean MSE, nMSE, control cost and LQG cost that no scheduler can beat");
  bound->add_option("file", options->file, "Scenario file (TOML)")->required();
  bound->add_option("--set", options->overrides, "Override a scenario key: key=value (repeatable)");
  bound->add_flag("--json", options->json, "Print JSON instead of text");
  bound->add_option("--max-age", options->max_age,
                    "Longest age in the metric tables (longer: tighter, slower)")
      ->check(CLI::Range(1, 10'000'000));
  bound->add_option("--attempts-per-slot", options->attempts_per_slot,
                    "Attempts that fit one slot (1: beacon schedules, and polling when a poll and "
                    "its answer fill a slot)")
      ->check(CLI::PositiveNumber);
  bound->callback([options] { run_bound(*options); });
}

}  // namespace ncsmac::cli
