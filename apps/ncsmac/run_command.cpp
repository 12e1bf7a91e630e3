#include "run_command.hpp"

#include <fmt/format.h>
#include <array>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string_view>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "command_exit.hpp"
#include "read_text.hpp"
#include "json_number.hpp"
#include "path_checks.hpp"
#include "ncsmac/experiment/point_record.hpp"
#include "ncsmac/experiment/progress_text.hpp"
#include "ncsmac/experiment/task_runner.hpp"
#include "ncsmac/scenario/run_limits.hpp"
#include "ncsmac/scenario/run_scenario.hpp"
#include "ncsmac/scenario/sweep.hpp"
#include "ncsmac/store/result_store.hpp"
#include "report_command.hpp"
#include "task_distribution.hpp"
#include "ncsmac/sim/confidence_interval.hpp"
#include "ncsmac/sim/attach_protocol.hpp"
#include "ncsmac/sim/run_kpis.hpp"

namespace ncsmac::cli {
namespace {

struct RunOptions {
  std::string file;
  std::vector<std::string> overrides;
  bool json = false;
  std::optional<std::size_t> threads;
  std::string trace_file;
  std::string database;
  bool quiet = false;
};

// Raised by SIGINT/SIGTERM: no new repetition starts and the running ones are abandoned within
// a sampling period of simulated time (experiment/task_runner.hpp); the finished ones are
// stored. The signal's number gives the exit status, 128 + signal, as a shell reports it.
std::atomic<bool> g_stop_requested{false};
std::atomic<int> g_stop_signal{0};
std::atomic<std::int64_t> g_first_signal_ns{0};

// A signal this soon after the first is the same request: timeout(1) sends its signal to the
// process and again to its process group, microseconds apart. A person's second Ctrl-C comes
// later than this.
constexpr std::int64_t kSameRequestNs = 250'000'000;

std::int64_t monotonic_ns() {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);  // async-signal-safe (POSIX.1-2008)
  return static_cast<std::int64_t>(now.tv_sec) * 1'000'000'000 + now.tv_nsec;
}

extern "C" void request_stop(int signal_number) {
  const std::int64_t now_ns = monotonic_ns();
  // The first signal's time is set in the same step that finds it the first: a signal of the
  // other kind that interrupts this handler sees it.
  std::int64_t first_ns = 0;
  if (g_first_signal_ns.compare_exchange_strong(first_ns, now_ns)) {
    g_stop_signal = signal_number;
    g_stop_requested = true;
    return;
  }
  // A second signal of either kind ends the process at once, by that signal (SQLite's journal
  // keeps the store consistent: each repetition is one transaction).
  if (now_ns - first_ns < kSameRequestNs) return;
  std::signal(signal_number, SIG_DFL);
  std::raise(signal_number);
}

// Handles SIGINT and SIGTERM for its lifetime.
class StopSignals {
 public:
  StopSignals() {
    g_stop_requested = false;
    g_stop_signal = 0;
    g_first_signal_ns = 0;
    std::signal(SIGINT, request_stop);
    std::signal(SIGTERM, request_stop);
  }
  ~StopSignals() {
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
  static int exit_status() { return 128 + g_stop_signal.load(); }
  static std::string_view name() { return g_stop_signal.load() == SIGTERM ? "SIGTERM" : "SIGINT"; }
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

nlohmann::json estimate_json(const sim::Estimate& e, std::string_view unit) {
  return {{"mean", number_json(e.mean)}, {"ci99_half_width", number_json(e.half_width)},
          {"repetitions", e.count}, {"unit", unit}};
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

// The per-loop KPIs the text table shows (all are in the JSON).
constexpr std::array<const Kpi<sim::LoopResult>*, 4> kLoopTableKpis = {
    &kpi_named(sim::kLoopKpis, "mean_aoi"), &kpi_named(sim::kLoopKpis, "mean_mse"),
    &kpi_named(sim::kLoopKpis, "mean_lqg_cost"), &kpi_named(sim::kLoopKpis, "delivery_share")};

// The detailed KPIs of a single point, from its repetitions in memory: every KPI of
// sim::kRepetitionKpis and sim::kLoopKpis in the JSON, a selection in the text.
void print_single_point(const RunOptions& options, const RunScenario& scenario,
                        const std::vector<sim::RunResult>& runs) {
  std::vector<sim::Estimate> network;
  for (const Kpi<sim::RunResult>& kpi : sim::kRepetitionKpis) {
    network.push_back(across(runs, [&](const sim::RunResult& r) { return kpi.number(r); }));
  }
  const std::size_t n = scenario.simulation.loops.size();
  const auto loop_estimate = [&](std::size_t i, const Kpi<sim::LoopResult>& kpi) {
    return across(runs, [&](const sim::RunResult& r) { return kpi.number(r.loops[i]); });
  };
  std::size_t diverged = 0;
  for (const sim::RunResult& r : runs) diverged += r.diverged ? 1 : 0;

  if (options.json) {
    nlohmann::json doc;
    doc["file"] = options.file;
    doc["scenario"] = scenario.file.name;
    doc["protocol"] = scenario.protocol.name;
    doc["loops"] = n;
    doc["repetitions"] = runs.size();
    doc["diverged_repetitions"] = diverged;
    doc["divergence_threshold"] = number_json(scenario.simulation.divergence_threshold);
    for (std::size_t k = 0; k < network.size(); ++k) {
      const Kpi<sim::RunResult>& kpi = sim::kRepetitionKpis[k];
      doc["network"][std::string(kpi.name)] = estimate_json(network[k], kpi.unit);
    }
    nlohmann::json loops = nlohmann::json::array();
    for (std::size_t i = 0; i < n; ++i) {
      nlohmann::json loop = {{"loop", i + 1}, {"class", scenario.loop_classes[i]}};
      for (const Kpi<sim::LoopResult>& kpi : sim::kLoopKpis) {
        loop[std::string(kpi.name)] = estimate_json(loop_estimate(i, kpi), kpi.unit);
      }
      loops.push_back(loop);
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
                           options.file, scenario.protocol.name, n, runs.size());
  for (std::size_t k = 0; k < network.size(); ++k) {
    const Kpi<sim::RunResult>& kpi = sim::kRepetitionKpis[k];
    std::cout << fmt::format("  {:<26}{} {}\n", kpi.name, estimate_text(network[k]), kpi.unit);
  }
  if (diverged > 0) {
    std::cout << fmt::format("  {} of {} repetitions diverged (a state's |x|^2 passed "
                             "run.divergence_threshold = {:g}), e.g. {}\n",
                             diverged, runs.size(), scenario.simulation.divergence_threshold,
                             std::find_if(runs.begin(), runs.end(), [](const sim::RunResult& r) {
                               return r.diverged;
                             })->divergence);
  }
  std::cout << fmt::format("  {:>4} {:<18}", "loop", "class");
  for (const auto* kpi : kLoopTableKpis) std::cout << fmt::format(" {:>14}", kpi->name);
  std::cout << '\n';
  for (std::size_t i = 0; i < n; ++i) {
    std::cout << fmt::format("  {:>4} {:<18}", i + 1, scenario.loop_classes[i]);
    for (const auto* kpi : kLoopTableKpis) std::cout << fmt::format(" {:>14.5g}", loop_estimate(i, *kpi).mean);
    std::cout << '\n';
  }
}

struct PreparedPoint {
  SweepPoint point;
  std::optional<RunScenario> scenario;  // nullopt: the point's scenario is invalid
  std::string error;
};

// Prints progress to stderr: a bar redrawn in place on a terminal, otherwise a line at every
// tenth of the work (and never more than every 10 s) so that logs stay short.
class ProgressPrinter {
 public:
  ProgressPrinter(std::size_t total, bool quiet)
      : total_(total), quiet_(quiet), terminal_(isatty(STDERR_FILENO) != 0),
        start_(std::chrono::steady_clock::now()) {}
  void update(std::size_t finished) {
    if (quiet_ || total_ == 0) return;
    const double elapsed_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (terminal_) {
      std::cerr << '\r' << experiment::progress_text(finished, total_, elapsed_s, true)
                << (finished == total_ ? "\n" : "") << std::flush;
      return;
    }
    const std::size_t tenth = finished * 10 / total_;
    if (tenth > last_tenth_ && (elapsed_s - last_print_s_ >= 10.0 || finished == total_)) {
      last_tenth_ = tenth;
      last_print_s_ = elapsed_s;
      std::cerr << experiment::progress_text(finished, total_, elapsed_s, false) << '\n';
    }
  }
  void end_line() {
    if (terminal_ && !quiet_) std::cerr << '\n';
  }

 private:
  std::size_t total_;
  bool quiet_;
  bool terminal_;
  std::chrono::steady_clock::time_point start_;
  std::size_t last_tenth_ = 0;
  double last_print_s_ = -1e9;
};

void check_paths(const RunOptions& options) {
  check_input_path(options.file, "scenario", PathKind::scenario);
  if (!options.database.empty()) check_output_path(options.database, "--db", PathKind::store);
  if (!options.trace_file.empty()) check_output_path(options.trace_file, "--trace", PathKind::trace);
}

// What the store keeps of `repetitions` repetitions of a point (scenario/run_limits.hpp).
double store_bytes_of(const RunScenario& scenario, std::size_t repetitions) {
  const sim::SimulationConfig& config = scenario.simulation;
  std::size_t values = 0;  // per traced step: x, x̂ and u
  for (const mac::LoopId loop : config.traced_loops) {
    const LtiSystem& system = config.loops[loop - 1].system;
    values = std::max(values, static_cast<std::size_t>(2 * system.state_dim() + system.input_dim()));
  }
  const Step stored_steps =
      std::min<Step>(scenario.trace_steps.last, config.step_count - 1) - scenario.trace_steps.first + 1;
  return estimated_store_bytes(config.loops.size(), repetitions, config.traced_loops.size(),
                               std::max<Step>(stored_steps, 0), values);
}

// Before the store is opened: the results of every point must fit on the store's disk (less
// what an existing store already holds).
void check_store_space(const RunOptions& options, const std::vector<PreparedPoint>& prepared) {
  if (options.database.empty()) return;
  double needed = 0;
  for (const PreparedPoint& p : prepared) {
    if (p.scenario) needed += store_bytes_of(*p.scenario, p.scenario->repetitions);
  }
  std::error_code error;
  const auto existing = std::filesystem::file_size(options.database, error);
  if (!error) needed -= static_cast<double>(existing);
  const std::filesystem::space_info space =
      std::filesystem::space(nearest_existing_folder(options.database), error);
  if (!error && needed > static_cast<double>(space.available)) {
    throw CommandExit{2, fmt::format("error: {}: --db: the results would need about {} and the disk has {} "
                                     "free; run fewer repetitions, loops or traced steps, or store elsewhere",
                                     options.database, bytes_text(needed),
                                     bytes_text(static_cast<double>(space.available)))};
  }
}

// The work of the repetitions to run, printed before a large run (1e9 loop-steps: half a
// minute to three minutes of one core, bench/README.md).
void announce_work(const RunOptions& options, const std::vector<PreparedPoint>& prepared,
                   const std::vector<experiment::RunTask>& tasks) {
  double work = 0;
  double store_bytes = 0;
  for (const experiment::RunTask& task : tasks) {
    const RunScenario& scenario = *prepared[task.point].scenario;
    work += loop_steps(scenario.simulation.loops.size(), static_cast<double>(scenario.simulation.step_count));
    store_bytes += store_bytes_of(scenario, 1);
  }
  constexpr double kAnnouncedWork = 1e9;
  if (work < kAnnouncedWork || options.quiet) return;
  std::cerr << fmt::format("{}: {} repetitions to run, {} loop-steps{}\n", options.file, tasks.size(),
                           work_text(work),
                           options.database.empty() ? ""
                                                    : fmt::format(", a store of about {}", bytes_text(store_bytes)));
}

// Every sweep point's scenario, its protocol attached; an invalid point keeps its error.
std::vector<PreparedPoint> prepare_points(const RunOptions& options) {
  const Sweep sweep = load_sweep(options.file, options.overrides);
  std::vector<PreparedPoint> prepared;
  for (const SweepPoint& point : sweep.points) {
    PreparedPoint p{point, std::nullopt, {}};
    std::vector<std::string> assignments = options.overrides;
    for (const std::string& a : point.assignments()) assignments.push_back(a);
    try {
      RunScenario scenario = load_run_scenario(options.file, assignments);
      sim::attach_protocol(scenario.protocol, scenario.simulation);
      p.scenario = std::move(scenario);
    } catch (const std::exception& e) {
      // One point alone: its error is the command's error (with the file and key).
      if (sweep.points.size() == 1) throw;
      p.error = point.label + ": " + e.what();
    }
    prepared.push_back(std::move(p));
  }
  if (std::none_of(prepared.begin(), prepared.end(), [](const PreparedPoint& p) { return p.scenario.has_value(); })) {
    throw std::runtime_error("every sweep point is invalid; the first: " + prepared.front().error);
  }
  return prepared;
}

const RunScenario& first_valid(const std::vector<PreparedPoint>& prepared) {
  return *std::find_if(prepared.begin(), prepared.end(), [](const PreparedPoint& p) {
            return p.scenario.has_value();
          })->scenario;
}

// A worker of a distributed run (task_distribution.hpp): the same points as the coordinator,
// simulated as it hands them out; it reads the scenario only and writes nothing.
void serve_as_worker(const RunOptions& options, TaskDistribution& distribution) {
  check_input_path(options.file, "scenario", PathKind::scenario);
  const StopSignals signals;
  const std::vector<PreparedPoint> prepared = prepare_points(options);
  std::vector<const sim::SimulationConfig*> configs;
  for (const PreparedPoint& p : prepared) {
    if (configs.size() <= p.point.index) configs.resize(p.point.index + 1, nullptr);
    if (p.scenario) configs[p.point.index] = &p.scenario->simulation;
  }
  distribution.serve(configs, options.threads.value_or(first_valid(prepared).threads),
                     store::scenario_hash(read_text(options.file), options.overrides), g_stop_requested);
}

void run_scenario(const RunOptions& options) {
  TaskDistribution& distribution = task_distribution();
  if (!distribution.coordinates()) {
    serve_as_worker(options, distribution);
    return;
  }
  check_paths(options);
  const StopSignals signals;
  const std::vector<PreparedPoint> prepared = prepare_points(options);
  const RunScenario& first = first_valid(prepared);
  const bool single = prepared.size() == 1;
  if (!options.trace_file.empty()) {
    if (!single) throw ConfigError(options.file, "sweep", "--trace writes one point's trace; for a sweep use --db (table traces)");
    if (first.simulation.traced_loops.empty()) {
      throw ConfigError(options.file, "run.trace_loops",
                        "--trace needs loops to trace, e.g. --set run.trace_loops=[1,2]");
    }
    // --trace keeps every repetition's trace until the last one ends.
    const double rows = loop_steps(first.simulation.traced_loops.size(),
                                   static_cast<double>(first.simulation.step_count), first.repetitions);
    if (rows > kMaxTraceRowsInMemory) {
      throw ConfigError(options.file, "run.repetitions",
                        fmt::format("--trace holds every repetition's trace until the run ends: {} "
                                    "repetitions × {} traced loops × {} steps are {} rows; at most {} "
                                    "(about 1 GB); use --db (traces are stored per repetition) or "
                                    "fewer repetitions", first.repetitions,
                                    first.simulation.traced_loops.size(), first.simulation.step_count,
                                    work_text(rows), work_text(kMaxTraceRowsInMemory)));
    }
  }

  check_store_space(options, prepared);
  store::ExperimentRecord experiment{first.file.name, first.file.description, options.file,
                                     read_text(options.file), options.overrides, first.simulation.seed};
  store::ResultStore store(options.database.empty() ? ":memory:" : options.database, experiment);
  std::vector<experiment::RunTask> tasks;
  for (const PreparedPoint& p : prepared) {
    if (!p.scenario) {
      store::PointRecord failed;
      failed.point_id = p.point.index;
      failed.label = p.point.label;
      store.add_point(failed);
      store.mark_failed(p.point.index, p.error);
      std::cerr << "point failed: " << p.error << '\n';
      continue;
    }
    store.add_point(experiment::point_record(p.point, *p.scenario));
    const std::vector<std::uint64_t> finished = store.finished_repetitions(p.point.index);
    for (std::uint64_t r = 0; r < p.scenario->repetitions; ++r) {
      if (!std::binary_search(finished.begin(), finished.end(), r)) {
        tasks.push_back({p.point.index, &p.scenario->simulation, r});
      }
    }
  }
  const std::size_t already = [&] {
    std::size_t total = 0;
    for (const store::StoredPoint& p : store.points()) total += p.finished;
    return total;
  }();
  if (already > 0 && !options.quiet) {
    std::cerr << fmt::format("{}: resuming; {} repetitions are stored, {} to run\n", options.database,
                             already, tasks.size());
  }

  announce_work(options, prepared, tasks);

  std::vector<sim::RunResult> single_runs;
  std::size_t failures = 0;
  ProgressPrinter progress(tasks.size(), options.quiet);
  experiment::TaskCallbacks callbacks;
  callbacks.on_result = [&](std::size_t point, sim::RunResult result) {
    const RunScenario& scenario = *prepared[point].scenario;
    store.add_repetition(point, result, {scenario.trace_steps.first, scenario.trace_steps.last});
    if (single) single_runs.push_back(std::move(result));
  };
  callbacks.on_failure = [&](std::size_t point, const std::string& error) {
    ++failures;
    store.mark_failed(point, error);
    progress.end_line();
    std::cerr << fmt::format("point failed: {}: {}\n", prepared[point].point.label, error);
  };
  callbacks.on_progress = [&](std::size_t finished, std::size_t) { progress.update(finished); };

  const std::size_t threads = options.threads.value_or(first.threads);
  const experiment::RunSummary summary =
      distribution.run(tasks, threads, store::scenario_hash(experiment.scenario_text, experiment.overrides),
                       g_stop_requested, callbacks);

  if (summary.stopped || g_stop_requested) {
    progress.end_line();
    const std::string abandoned =
        summary.abandoned == 0 ? std::string()
        : summary.abandoned == 1
            ? std::string("; 1 running repetition was abandoned, nothing of it kept")
            : fmt::format("; {} running repetitions were abandoned, nothing of them kept", summary.abandoned);
    throw CommandExit{
        StopSignals::exit_status(),
        options.database.empty()
            ? fmt::format("stopped by {}: {} of {} repetitions had finished{}; nothing was stored "
                          "(run with --db FILE to keep results and resume)",
                          StopSignals::name(), summary.finished, tasks.size(), abandoned)
            : fmt::format("stopped by {}: {} of {} repetitions finished and are stored in {}{}; the "
                          "store holds {} finished repetitions in all. Run the same command again to "
                          "resume.",
                          StopSignals::name(), summary.finished, tasks.size(), options.database, abandoned,
                          already + summary.finished)};
  }
  if (single && options.database.empty() && failures == 0) {
    std::sort(single_runs.begin(), single_runs.end(),
              [](const sim::RunResult& a, const sim::RunResult& b) { return a.repetition < b.repetition; });
    if (!options.trace_file.empty()) write_trace(options.trace_file, single_runs);
    print_single_point(options, first, single_runs);
  } else {
    print_store_report(store, options.json, std::cout);
  }
  const std::size_t failed_points = static_cast<std::size_t>(
      std::count_if(prepared.begin(), prepared.end(), [](const PreparedPoint& p) { return !p.scenario; }));
  if (failures + failed_points > 0) {
    throw CommandExit{1, fmt::format("{} of {} points failed (see above; the others are complete)",
                                     failures + failed_points, prepared.size())};
  }
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto options = std::make_shared<RunOptions>();
  CLI::App* run = app.add_subcommand("run", "Simulate a scenario (and its sweep) and print its KPIs with 99 % CIs");
  run->add_option("file", options->file, "Scenario file (TOML)")->required();
  run->add_option("--set", options->overrides, "Override a scenario value: dotted.key=value")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  run->add_flag("--json", options->json, "Print JSON instead of text");
  run->add_option("--threads", options->threads, "Worker threads (default: the scenario's run.threads; 0 = all cores)");
  run->add_option("--trace", options->trace_file,
                  "Write the per-step trace (t, AoI, x, x̂, u) of run.trace_loops to this CSV file");
  run->add_option("--db", options->database,
                  "Store every repetition in this SQLite file (docs/results-store.md); rerunning "
                  "the same command resumes");
  run->add_flag("--quiet", options->quiet, "No progress output");
  run->callback([options] { run_scenario(*options); });
}

}  // namespace ncsmac::cli
