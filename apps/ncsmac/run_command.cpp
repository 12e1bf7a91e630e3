#include "run_command.hpp"

#include <fmt/format.h>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "ncsmac/scenario/run_scenario.hpp"
#include "ncsmac/sim/confidence_interval.hpp"
#include "ncsmac/sim/protocol_factory.hpp"
#include "ncsmac/sim/repetitions.hpp"

namespace ncsmac::cli {
namespace {

struct RunOptions {
  std::string file;
  std::vector<std::string> overrides;
  bool json = false;
  std::optional<std::size_t> threads;
  std::string trace_file;
};

std::string joined(const std::vector<double>& values) {
  std::string text;
  for (std::size_t i = 0; i < values.size(); ++i) text += fmt::format("{}{:.17g}", i ? ";" : "", values[i]);
  return text;
}

// One CSV row per traced loop and step: repetition, loop, step, AoI, then x, x̂ and u with
// their entries separated by ';' (loops may differ in dimension).
void write_trace(const std::string& file, const std::vector<sim::RunResult>& runs) {
  std::ofstream out(file);
  if (!out) throw std::runtime_error(fmt::format("{}: cannot open the trace file for writing", file));
  out << "repetition,loop,step,age,state,estimate,input\n";
  for (const sim::RunResult& run : runs) {
    for (const sim::TraceRow& row : run.trace) {
      out << fmt::format("{},{},{},{},{},{},{}\n", run.repetition, row.loop, row.step, row.age,
                         joined(row.state), joined(row.estimate), joined(row.input));
    }
  }
}

nlohmann::json number_json(double value) {
  if (std::isfinite(value)) return value;
  if (std::isnan(value)) return nullptr;
  return value > 0 ? "inf" : "-inf";
}

nlohmann::json estimate_json(const sim::Estimate& e) {
  return {{"mean", number_json(e.mean)}, {"ci99_half_width", number_json(e.half_width)},
          {"repetitions", e.count}};
}

template <typename Get>
sim::Estimate across(const std::vector<sim::RunResult>& runs, Get get) {
  std::vector<double> values;
  values.reserve(runs.size());
  for (const sim::RunResult& run : runs) values.push_back(get(run));
  return sim::estimate_mean(values);
}

std::string estimate_text(const sim::Estimate& e) {
  if (!std::isfinite(e.mean)) return fmt::format("{:>12}", e.mean);
  return fmt::format("{:>12.5g} ± {:<10.3g}", e.mean, e.half_width);
}

void run_scenario(const RunOptions& options) {
  RunScenario scenario = load_run_scenario(options.file, options.overrides);
  sim::attach_protocol(scenario.protocol, scenario.simulation);
  if (!options.trace_file.empty() && scenario.simulation.traced_loops.empty()) {
    throw ConfigError(options.file, "run.trace_loops",
                      "--trace needs loops to trace, e.g. --set run.trace_loops=[1,2]");
  }
  const std::size_t threads = options.threads.value_or(scenario.threads);
  const bool terminal = isatty(STDERR_FILENO) != 0;
  const auto progress = [&](std::size_t done, std::size_t total) {
    if (terminal) {
      std::cerr << fmt::format("\rrepetition {}/{}", done, total) << (done == total ? "\n" : "")
                << std::flush;
    }
  };
  const std::vector<sim::RunResult> runs =
      sim::run_repetitions(scenario.simulation, scenario.repetitions, threads, progress);
  if (!options.trace_file.empty()) write_trace(options.trace_file, runs);

  struct Row {
    const char* name;
    sim::Estimate value;
  };
  const std::vector<Row> network = {
      {"mean_aoi", across(runs, [](const sim::RunResult& r) { return r.network.mean_age; })},
      {"mean_mse", across(runs, [](const sim::RunResult& r) { return r.network.mean_mse; })},
      {"mean_nmse", across(runs, [](const sim::RunResult& r) { return r.network.mean_nmse; })},
      {"mean_estimation_error_sq",
       across(runs, [](const sim::RunResult& r) { return r.network.mean_estimation_error_sq; })},
      {"mean_lqg_cost", across(runs, [](const sim::RunResult& r) { return r.network.mean_lqg_cost; })},
      {"max_aoi", across(runs, [](const sim::RunResult& r) { return static_cast<double>(r.network.max_age); })},
      {"transmissions", across(runs, [](const sim::RunResult& r) { return static_cast<double>(r.transmissions); })},
      {"deliveries", across(runs, [](const sim::RunResult& r) { return static_cast<double>(r.deliveries); })},
      {"collisions", across(runs, [](const sim::RunResult& r) { return static_cast<double>(r.collisions); })},
      {"mean_poll_round_trip_ms", across(runs, [](const sim::RunResult& r) {
         return r.poll_round_trips > 0 ? r.mean_poll_round_trip_ms : std::nan("");
       })},
  };
  std::size_t diverged = 0;
  for (const sim::RunResult& r : runs) diverged += r.diverged ? 1 : 0;
  const std::size_t n = scenario.simulation.loops.size();

  if (options.json) {
    nlohmann::json doc;
    doc["file"] = options.file;
    doc["scenario"] = scenario.file.name;
    doc["protocol"] = std::string(sim::to_string(scenario.protocol.name));
    doc["loops"] = n;
    doc["repetitions"] = runs.size();
    doc["diverged_repetitions"] = diverged;
    for (const Row& row : network) doc["network"][row.name] = estimate_json(row.value);
    nlohmann::json loops = nlohmann::json::array();
    for (std::size_t i = 0; i < n; ++i) {
      const auto loop = [&](auto get) {
        return estimate_json(across(runs, [&](const sim::RunResult& r) { return get(r.loops[i]); }));
      };
      loops.push_back({{"loop", i + 1},
                       {"class", scenario.loop_classes[i]},
                       {"mean_aoi", loop([](const sim::LoopResult& l) { return l.mean_age; })},
                       {"mean_mse", loop([](const sim::LoopResult& l) { return l.mean_mse; })},
                       {"mean_nmse", loop([](const sim::LoopResult& l) { return l.mean_nmse; })},
                       {"mean_lqg_cost", loop([](const sim::LoopResult& l) { return l.mean_lqg_cost; })},
                       {"delivery_share", loop([](const sim::LoopResult& l) { return l.delivery_share; })},
                       {"max_aoi", loop([](const sim::LoopResult& l) { return static_cast<double>(l.max_age); })},
                       {"transmissions", loop([](const sim::LoopResult& l) { return static_cast<double>(l.transmissions); })},
                       {"deliveries", loop([](const sim::LoopResult& l) { return static_cast<double>(l.deliveries); })},
                       {"collisions", loop([](const sim::LoopResult& l) { return static_cast<double>(l.collisions); })},
                       {"link_losses", loop([](const sim::LoopResult& l) { return static_cast<double>(l.link_losses); })},
                       {"half_duplex_losses", loop([](const sim::LoopResult& l) { return static_cast<double>(l.half_duplex_losses); })}});
    }
    doc["per_loop"] = loops;
    nlohmann::json divergences = nlohmann::json::array();
    for (const sim::RunResult& r : runs) {
      if (r.diverged) divergences.push_back({{"repetition", r.repetition}, {"what", r.divergence}});
    }
    doc["divergences"] = divergences;
    std::cout << doc.dump(2) << '\n';
    return;
  }
  std::cout << fmt::format("{}: {} with N = {}, {} repetitions, 99 % confidence intervals\n",
                           options.file, sim::to_string(scenario.protocol.name), n, runs.size());
  for (const Row& row : network) std::cout << fmt::format("  {:<26}{}\n", row.name, estimate_text(row.value));
  if (diverged > 0) {
    std::cout << fmt::format("  {} of {} repetitions diverged (the run ended early), e.g. {}\n",
                             diverged, runs.size(),
                             std::find_if(runs.begin(), runs.end(), [](const sim::RunResult& r) {
                               return r.diverged;
                             })->divergence);
  }
  std::cout << fmt::format("  {:>4} {:<18} {:>10} {:>12} {:>12} {:>8}\n", "loop", "class", "mean AoI",
                           "mean MSE", "LQG cost", "share");
  for (std::size_t i = 0; i < n; ++i) {
    const auto mean = [&](auto get) {
      return across(runs, [&](const sim::RunResult& r) { return get(r.loops[i]); }).mean;
    };
    std::cout << fmt::format("  {:>4} {:<18} {:>10.4g} {:>12.5g} {:>12.5g} {:>8.3f}\n", i + 1,
                             scenario.loop_classes[i],
                             mean([](const sim::LoopResult& l) { return l.mean_age; }),
                             mean([](const sim::LoopResult& l) { return l.mean_mse; }),
                             mean([](const sim::LoopResult& l) { return l.mean_lqg_cost; }),
                             mean([](const sim::LoopResult& l) { return l.delivery_share; }));
  }
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto options = std::make_shared<RunOptions>();
  CLI::App* run = app.add_subcommand("run", "Simulate a scenario and print its KPIs with 99 % CIs");
  run->add_option("file", options->file, "Scenario file (TOML)")->required();
  run->add_option("--set", options->overrides, "Override a scenario value: dotted.key=value")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  run->add_flag("--json", options->json, "Print JSON instead of text");
  run->add_option("--threads", options->threads, "Worker threads (default: the scenario's run.threads; 0 = all cores)");
  run->add_option("--trace", options->trace_file,
                  "Write the per-step trace (t, AoI, x, x̂, u) of run.trace_loops to this CSV file");
  run->callback([options] { run_scenario(*options); });
}

}  // namespace ncsmac::cli
