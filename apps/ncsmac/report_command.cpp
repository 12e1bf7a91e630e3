#include "report_command.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string_view>
#include <utility>
#include <nlohmann/json.hpp>

#include "json_number.hpp"
#include "path_checks.hpp"
#include "point_bounds.hpp"
#include "ncsmac/sim/confidence_interval.hpp"
#include "ncsmac/sim/run_kpis.hpp"

namespace ncsmac::cli {
namespace {

struct ReportOptions {
  std::string database;
  bool json = false;
  std::string csv_table;
};

// The network KPIs the text summary shows (the JSON has all of sim::kRepetitionKpis).
constexpr std::array<const Kpi<sim::RunResult>*, 3> kTableKpis = {
    &kpi_named(sim::kRepetitionKpis, "mean_aoi"), &kpi_named(sim::kRepetitionKpis, "mean_mse"),
    &kpi_named(sim::kRepetitionKpis, "mean_lqg_cost")};

// The KPIs a bound of docs/bound.md applies to, with its metric.
constexpr std::array<std::pair<std::string_view, sim::BoundMetric>, 3> kBoundedKpis = {{
    {"mean_mse", sim::BoundMetric::mse},
    {"mean_nmse", sim::BoundMetric::nmse},
    {"mean_lqg_cost", sim::BoundMetric::lqg_cost},
}};

std::string ratio_text(const sim::Estimate& e, const std::optional<PointBounds>& bounds,
                       sim::BoundMetric metric) {
  if (!bounds || e.count == 0 || !std::isfinite(e.mean)) return fmt::format("{:>8}", "-");
  return fmt::format("{:>8.4g}", e.mean / bounds->by_metric.at(metric).value);
}

std::string estimate_text(const sim::Estimate& e) {
  if (e.count == 0) return fmt::format("{:>21}", "-");
  if (!std::isfinite(e.mean)) return fmt::format("{:>21}", e.mean);
  return fmt::format("{:>10.4g} ± {:<8.2g}", e.mean, e.half_width);
}

}  // namespace

void print_store_report(store::ResultStore& store, bool json, std::ostream& out) {
  const store::ExperimentRecord experiment = store.experiment();
  const std::vector<store::StoredPoint> points = store.points();
  StoredPointBounds bounds_of(experiment);
  if (json) {
    nlohmann::json doc;
    doc["experiment"] = experiment.name;
    doc["file"] = experiment.file;
    doc["scenario_hash"] = store.stored_hash();
    doc["points"] = nlohmann::json::array();
    for (const store::StoredPoint& p : points) {
      nlohmann::json point = {{"point_id", p.point_id}, {"label", p.label},   {"protocol", p.protocol},
                              {"loops", p.loops},       {"status", p.status}, {"repetitions", p.finished}};
      if (!p.error.empty()) point["error"] = p.error;
      for (const Kpi<sim::RunResult>& kpi : sim::kRepetitionKpis) {
        const std::string column(kpi.name);
        const sim::Estimate e = sim::estimate_mean(store.repetition_column(p.point_id, column));
        point["network"][column] = {{"mean", number_json(e.mean)},
                                    {"ci99_half_width", number_json(e.half_width)},
                                    {"unit", kpi.unit}};
      }
      std::string why_not;
      if (const auto bounds = bounds_of.of(p.point_id, why_not)) {
        nlohmann::json bound = {{"deliveries_per_sample_period",
                                 number_json(bounds->deliveries_per_sample_period)}};
        for (const auto& [column, metric] : kBoundedKpis) {
          const double value = bounds->by_metric.at(metric).value;
          const double mean = point["network"][std::string(column)]["mean"].is_number()
                                  ? point["network"][std::string(column)]["mean"].get<double>()
                                  : std::nan("");
          bound[std::string(column)] = {{"bound", number_json(value)},
                                        {"ratio", number_json(mean / value)}};
        }
        point["bound"] = bound;
      } else {
        point["bound"] = {{"unavailable", why_not}};
      }
      double diverged = 0;
      for (const double d : store.repetition_column(p.point_id, "diverged")) diverged += d;
      point["diverged_repetitions"] = diverged;
      point["divergence_threshold"] = number_json(p.divergence_threshold);
      doc["points"].push_back(point);
    }
    out << doc.dump(2) << '\n';
    return;
  }
  std::size_t done = 0, failed = 0;
  for (const store::StoredPoint& p : points) {
    done += p.status == "done" ? 1 : 0;
    failed += p.status == "failed" ? 1 : 0;
  }
  out << fmt::format("{} ({}): {} points, {} done, {} failed; 99 % confidence intervals over repetitions\n",
                     experiment.name, experiment.file, points.size(), done, failed);
  std::size_t label_width = 5;
  for (const store::StoredPoint& p : points) label_width = std::max(label_width, p.label.size());
  out << fmt::format("{:>4}  {:<{}}  {:<7} {:>5} ", "#", "point", label_width, "status", "reps");
  for (const auto* kpi : kTableKpis) out << fmt::format(" {:^21}", kpi->name);
  out << fmt::format(" {:>8} {:>8} {:>8}\n", "MSE/bnd", "LQG/bnd", "diverged");
  std::vector<std::string> unbounded;
  for (const store::StoredPoint& p : points) {
    double diverged = 0;
    for (const double d : store.repetition_column(p.point_id, "diverged")) diverged += d;
    out << fmt::format("{:>4}  {:<{}}  {:<7} {:>5} ", p.point_id, p.label.empty() ? p.protocol : p.label,
                       label_width, p.status, fmt::format("{}/{}", p.finished, p.repetitions));
    std::map<std::string_view, sim::Estimate> estimates;
    for (const auto* kpi : kTableKpis) {
      estimates[kpi->name] = sim::estimate_mean(store.repetition_column(p.point_id, std::string(kpi->name)));
      out << ' ' << estimate_text(estimates[kpi->name]);
    }
    std::string why_not;
    const std::optional<PointBounds> bounds = bounds_of.of(p.point_id, why_not);
    if (!bounds) unbounded.push_back(fmt::format("#{}: {}", p.point_id, why_not));
    out << ' ' << ratio_text(estimates.at("mean_mse"), bounds, sim::BoundMetric::mse);
    out << ' ' << ratio_text(estimates.at("mean_lqg_cost"), bounds, sim::BoundMetric::lqg_cost);
    out << fmt::format(" {:>8}\n", static_cast<long>(diverged));
    if (!p.error.empty()) out << fmt::format("      error: {}\n", p.error);
  }
  // One definition of divergence (docs/divergence.md), the threshold each point ran with.
  std::vector<double> thresholds;
  for (const store::StoredPoint& p : points) {
    if (!std::isnan(p.divergence_threshold) &&
        std::find(thresholds.begin(), thresholds.end(), p.divergence_threshold) == thresholds.end()) {
      thresholds.push_back(p.divergence_threshold);
    }
  }
  if (!thresholds.empty()) {
    out << fmt::format("diverged: repetitions in which a state's |x|^2 passed run.divergence_threshold = {:g}\n",
                       fmt::join(thresholds, ", "));
  }
  out << "MSE/bnd, LQG/bnd: the mean over the lower bound no scheduler can beat (docs/bound.md)\n";
  for (const std::string& line : unbounded) out << fmt::format("  no bound for {}\n", line);
}

void add_report_command(CLI::App& app) {
  auto options = std::make_shared<ReportOptions>();
  CLI::App* report = app.add_subcommand("report", "Summarise a result store (ncsmac run --db) with 99 % CIs");
  report->add_option("database", options->database, "Result store (SQLite)")->required();
  report->add_flag("--json", options->json, "Print JSON instead of text");
  report->add_option("--csv", options->csv_table, "Write a table as CSV to stdout instead")
      ->check(CLI::IsMember({"points", "repetitions", "loops"}));
  report->callback([options] {
    check_input_path(options->database, "store", PathKind::store);
    store::ResultStore store(options->database);
    if (!options->csv_table.empty()) {
      store.write_csv(options->csv_table, std::cout);
      return;
    }
    print_store_report(store, options->json, std::cout);
  });
}

}  // namespace ncsmac::cli
