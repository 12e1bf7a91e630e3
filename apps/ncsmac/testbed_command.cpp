// `ncsmac testbed FILE.toml`: the orchestrator of the real-time testbed (docs/testbed.md).
// For every sweep point and repetition it starts the air, the gateway and, per loop, a radio,
// a controller and a plant (one process each, as in the paper's lab; for large N grouped, one
// process per role for each group of --loops-per-process loops), hands them one epoch,
// waits until every plant and controller has run the scenario's steps, stops the rest, and
// stores the repetition in the same result store as `ncsmac run --db`. With --radio gnuradio
// the GNU Radio module's virtual_air flowgraph takes the air's, the gateway's and the radios'
// places (testbed_flowgraph.hpp).
#include <fmt/format.h>
#include <unistd.h>

#include <asio/io_context.hpp>
#include <asio/ip/udp.hpp>
#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <random>
#include <sstream>
#include <thread>

#include "child_processes.hpp"
#include "command_exit.hpp"
#include "path_checks.hpp"
#include "read_text.hpp"
#include "ncsmac/core/config_error.hpp"
#include "ncsmac/experiment/point_record.hpp"
#include "ncsmac/experiment/progress_text.hpp"
#include "ncsmac/mac/wire_format.hpp"
#include "ncsmac/scenario/run_scenario.hpp"
#include "ncsmac/scenario/sweep.hpp"
#include "ncsmac/store/result_store.hpp"
#include "ncsmac/testbed/port_layout.hpp"
#include "ncsmac/testbed/testbed_clock.hpp"
#include "ncsmac/testbed/udp_endpoint.hpp"
#include "process_report_json.hpp"
#include "report_command.hpp"
#include "start_barrier.hpp"
#include "testbed_commands.hpp"
#include "testbed_flowgraph.hpp"
#include "testbed_run_result.hpp"
#include "testbed_process.hpp"
#include "testbed_scenario.hpp"
#include "testbed_timing_report.hpp"
#include "testbed_verdict.hpp"

namespace ncsmac::cli {
namespace {

namespace fs = std::filesystem;

struct TestbedOptions {
  std::string file;
  std::vector<std::string> overrides;
  std::string database;
  double time_scale = 1.0;
  std::string address;
  std::string log_level = "warn";
  std::string work_dir;
  std::string capture;  // --pcap
  std::size_t loops_per_process = 0;  // 0: kAutoGroupingAbove decides
  int rt_priority = 0;                // handed to every process
  std::int64_t spin_us = 0;           // handed to every process
  bool quiet = false;
  std::string radio = "virtual";  // --radio: "virtual" (the testbed's air) or "gnuradio"
};

// Where the air of one repetition writes its capture: --pcap's path for a run of one
// repetition, else that path with "-p<point>-r<repetition>" before its extension.
std::string capture_path(const std::string& given, std::size_t repetitions_total,
                         std::size_t point, std::uint64_t repetition) {
  if (given.empty() || repetitions_total == 1) return given;
  const fs::path path(given);
  return (path.parent_path() /
          fmt::format("{}-p{}-r{}{}", path.stem().string(), point, repetition,
                      path.extension().string()))
      .string();
}

// Grouped mode by default: one process per loop up to this N (the paper's lab has 15 loops),
// beyond it kAutoGroups processes per role, so a 2-core machine runs 2 + 3·4 processes rather
// than 2 + 3N.
constexpr std::size_t kAutoGroupingAbove = 15;
constexpr std::size_t kAutoGroups = 4;

// How many loops each plant, controller and radio process serves.
std::size_t loops_per_process(const TestbedOptions& options, std::size_t loops) {
  if (options.loops_per_process != 0) return std::min(options.loops_per_process, loops);
  if (loops <= kAutoGroupingAbove) return 1;
  return (loops + kAutoGroups - 1) / kAutoGroups;
}

std::atomic<bool> g_stop_requested{false};

extern "C" void request_testbed_stop(int) {
  g_stop_requested = true;
}

// After the start barrier: what a ready process still does before the epoch (bind, build its
// machines, arm its first timer).
constexpr std::chrono::milliseconds kStartMargin{100};
constexpr std::chrono::milliseconds kStartMarginPerProcess{2};
// With --radio gnuradio the epoch is fixed before the flowgraph starts, which cannot wait at
// the barrier: the flowgraph imports GNU Radio (1.9 s) and builds and starts 2(N + 1) PHY
// blocks (0.9 s for N = 4, 3.0 s for N = 15) before its MAC blocks run (measured at load
// average 13 on the 2-core machine), and each C++ child needs ~20 ms of CPU to load the
// scenario (30 ms a process left none late at load average 19).
constexpr std::chrono::milliseconds kFlowgraphStartMargin{2900};
constexpr std::chrono::milliseconds kFlowgraphStartMarginPerLoop{200};
constexpr std::chrono::milliseconds kFixedStartMarginPerProcess{30};
// How long after the last step a child may take to end before it counts as hung.
constexpr std::chrono::seconds kEndMargin{10};

// A base port whose whole layout (2 + 3N ports) is free on `address` now: tried from random
// bases in 20000..59999, each port bound and released. Another program may still take a port
// before the children bind it; the child then fails naming the port and the run says so.
std::uint16_t free_base_port(const asio::ip::address& address, std::size_t loops) {
  asio::io_context io;
  std::mt19937 pick(static_cast<std::uint32_t>(getpid()) ^
                    static_cast<std::uint32_t>(testbed::TestbedClock::steady_now_ns()));
  const std::size_t size = 2 + 3 * loops;
  for (int attempt = 0; attempt < 100; ++attempt) {
    const auto base =
        static_cast<std::uint16_t>(20000 + pick() % static_cast<std::uint32_t>(40000 - size));
    bool free = true;
    for (std::size_t k = 0; k < size && free; ++k) {
      asio::ip::udp::socket socket(io);
      std::error_code error;
      socket.open(address.is_v4() ? asio::ip::udp::v4() : asio::ip::udp::v6(), error);
      if (!error)
        socket.bind(asio::ip::udp::endpoint(address, static_cast<std::uint16_t>(base + k)), error);
      free = !error;
    }
    if (free) return base;
  }
  throw std::runtime_error(
      fmt::format("no {} free UDP ports in a row on {}", size, address.to_string()));
}

struct RepetitionRun {
  sim::RunResult result;
  TestbedTiming timing;
  RealTimeAssessment real_time;
};

RepetitionRun run_repetition(const TestbedOptions& options,
                             const std::vector<std::string>& assignments,
                             const RunScenario& scenario, std::uint64_t repetition,
                             const std::string& label, std::size_t repetitions_total,
                             std::size_t repetitions_done, const std::string& capture) {
  const testbed::TestbedSetup setup = testbed_setup(scenario, repetition);
  const std::size_t n = setup.loop_count();
  const asio::ip::address address = testbed::endpoint_address(options.address);
  const std::uint16_t base = free_base_port(address, n);
  const fs::path dir = fs::path(options.work_dir) / fmt::format("rep{}-{}", repetition, getpid());
  fs::create_directories(dir);
  const std::size_t group = loops_per_process(options, n);
  const std::size_t groups = (n + group - 1) / group;
  const bool gnuradio = options.radio == "gnuradio";
  // The processes that wait at the start barrier: all but the flowgraph.
  const auto waiting = static_cast<std::size_t>(gnuradio ? 2 * groups : 2 + 3 * groups);
  const fs::path barrier_dir = dir / "start";
  fs::create_directories(barrier_dir);
  const StartBarrier barrier(barrier_dir);
  const auto margin_ns = [](std::chrono::milliseconds margin) {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(margin).count();
  };
  std::int64_t epoch = 0;
  if (gnuradio) {
    epoch = testbed::TestbedClock::steady_now_ns() +
            margin_ns(kFlowgraphStartMargin + static_cast<int>(n) * kFlowgraphStartMarginPerLoop +
                      static_cast<int>(waiting) * kFixedStartMarginPerProcess);
    barrier.publish_epoch(epoch);
  }

  std::vector<std::string> common{options.file};
  for (const std::string& a : assignments) {
    common.push_back("--set");
    common.push_back(a);
  }
  for (const std::string& a :
       {std::string("--repetition"), std::to_string(repetition), std::string("--start-barrier"),
        barrier_dir.string(), std::string("--time-scale"), fmt::format("{}", options.time_scale),
        std::string("--base-port"), std::to_string(base), std::string("--log-level"),
        options.log_level, std::string("--rt-priority"), std::to_string(options.rt_priority),
        std::string("--spin-us"), std::to_string(options.spin_us)}) {
    common.push_back(a);
  }
  if (!options.address.empty()) {
    common.push_back("--address");
    common.push_back(options.address);
  }
  const std::string program = own_executable();
  ChildProcesses children;
  std::vector<fs::path> report_files;
  std::vector<std::size_t> finite;  // plants and controllers: they end by themselves
  // One process of `role` for loops first..last (first = 0: the air or the gateway).
  const auto start = [&](const std::string& role, mac::LoopId first, mac::LoopId last) {
    std::vector<std::string> args{role};
    args.insert(args.end(), common.begin(), common.end());
    const std::string name = first == 0      ? role
                             : first == last ? fmt::format("{} {}", role, first)
                                             : fmt::format("{} {}-{}", role, first, last);
    const fs::path report = dir / (first == 0      ? role + ".json"
                                   : first == last ? fmt::format("{}-{}.json", role, first)
                                                   : fmt::format("{}-{}-{}.json", role, first, last));
    fs::remove(report);
    args.push_back("--report");
    args.push_back(report.string());
    if (first != 0) {
      args.push_back("--loop");
      args.push_back(std::to_string(first));
    }
    if (last != first) {
      args.push_back("--last-loop");
      args.push_back(std::to_string(last));
    }
    if (role == "air" && !capture.empty()) {
      args.push_back("--pcap");
      args.push_back(capture);
    }
    report_files.push_back(report);
    const std::size_t index = children.start(name, program, args);
    if (role == "plant" || role == "controller") finite.push_back(index);
  };
  const auto start_groups = [&](const std::string& role) {
    for (std::size_t first = 1; first <= n; first += group) {
      start(role, static_cast<mac::LoopId>(first),
            static_cast<mac::LoopId>(std::min(n, first + group - 1)));
    }
  };
  if (gnuradio) {
    const fs::path report = dir / "virtual_air.json";
    fs::remove(report);
    const FlowgraphCommand flowgraph =
        virtual_air_command(setup, epoch, base, address.to_string(), report.string());
    report_files.push_back(report);
    children.start("virtual_air", flowgraph.program, flowgraph.arguments);
  } else {
    start("air", 0, 0);
    start("gateway", 0, 0);
    start_groups("radio");
  }
  start_groups("controller");
  start_groups("plant");

  const bool terminal = isatty(STDERR_FILENO) != 0 && !options.quiet;
  // Ctrl-C, or a child that failed: every child is stopped and the run ends, saying why.
  // `progress_shown`: a progress line is open on the terminal, to end first.
  const auto stop_if_interrupted_or_failed = [&](bool progress_shown) {
    children.poll();
    if (g_stop_requested) {
      children.stop_all(std::chrono::milliseconds(2000));
      if (progress_shown) std::cerr << '\n';
      throw CommandExit{
          130, options.database.empty()
                   ? std::string("interrupted; every testbed process was stopped and nothing was "
                                 "stored (run with --db FILE to keep repetitions and resume)")
                   : fmt::format("interrupted; every testbed process was stopped. The repetitions "
                                 "done before are in {}; the same command resumes.",
                                 options.database)};
    }
    if (const Child* failed = children.failed()) {
      const std::string name = failed->name;
      const int status = failed->status;
      children.stop_all(std::chrono::milliseconds(2000));
      throw std::runtime_error(
          fmt::format("testbed process {} failed ({}); see its messages above", name,
                      WIFEXITED(status) ? fmt::format("exit status {}", WEXITSTATUS(status))
                                        : fmt::format("signal {}", WTERMSIG(status))));
    }
  };

  // The epoch once every process has loaded its scenario and waits, a little ahead of now so
  // that each can bind its sockets and arm its first timers before it.
  for (;;) {
    stop_if_interrupted_or_failed(false);
    if (gnuradio || barrier.ready_count() >= waiting) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  if (!gnuradio) {
    epoch = testbed::TestbedClock::steady_now_ns() +
            margin_ns(kStartMargin + static_cast<int>(waiting) * kStartMarginPerProcess);
    barrier.publish_epoch(epoch);
  }
  const testbed::TestbedClock clock(epoch, options.time_scale);

  const DurationNs run_ns = setup.step_count * setup.sample_period;
  const auto end_by = clock.to_steady(run_ns) + kEndMargin;
  auto last_print = std::chrono::steady_clock::now();
  for (;;) {
    stop_if_interrupted_or_failed(terminal);
    if (std::none_of(finite.begin(), finite.end(),
                     [&](std::size_t k) { return children.running(k); }))
      break;
    if (std::chrono::steady_clock::now() > end_by) {
      children.stop_all(std::chrono::milliseconds(2000));
      throw std::runtime_error(
          "a plant or controller did not end within 10 s of the run's end; all were stopped");
    }
    const auto now = std::chrono::steady_clock::now();
    if (terminal && now - last_print > std::chrono::milliseconds(200)) {
      last_print = now;
      const double scenario_s = std::max(0.0, to_seconds(clock.now()));
      std::cerr << fmt::format("\r{}repetition {}/{}: {:.1f} of {:.1f} s (scenario time)   ",
                               label.empty() ? "" : label + ": ", repetitions_done + 1,
                               repetitions_total, std::min(scenario_s, to_seconds(run_ns)),
                               to_seconds(run_ns))
                << std::flush;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  children.stop_all(std::chrono::milliseconds(5000));
  if (terminal) std::cerr << '\n';
  if (const Child* failed = children.failed()) {
    throw std::runtime_error(fmt::format("testbed process {} did not stop cleanly (status {})",
                                         failed->name, failed->status));
  }
  std::vector<testbed::ProcessReport> reports;
  RepetitionRun run;
  for (const fs::path& file : report_files) {
    std::ifstream in(file);
    if (!in)
      throw std::runtime_error(fmt::format("{}: the process wrote no report", file.string()));
    // A grouped process writes an array: one report per loop it served.
    const nlohmann::json json = nlohmann::json::parse(in);
    for (const nlohmann::json& one : json.is_array() ? json : nlohmann::json::array({json})) {
      reports.push_back(report_from_json(one, file.string()));
      run.timing.add(reports.back(), clock.real_ns(setup.sample_period));
    }
  }
  run.result = testbed_run_result(setup, reports);
  run.real_time = assess_real_time(run.timing, clock.real_ns(timing_tolerance(setup)),
                                   clock.real_ns(setup.sample_period));
  for (const RoleLateness& role : run.real_time.roles)
    run.timing.counters[role.role + ".late_timers"] = role.past_tolerance;
  fs::remove_all(dir);
  return run;
}

void run_testbed(const TestbedOptions& given) {
  TestbedOptions options = given;
  const bool own_work_dir = options.work_dir.empty();
  if (own_work_dir) {
    options.work_dir =
        (fs::temp_directory_path() / fmt::format("ncsmac-testbed-{}", getpid())).string();
  }
  const testbed::TestbedClock check(0, options.time_scale);  // the time scale's check
  if (options.radio == "gnuradio" && options.time_scale != 1.0) {
    throw std::runtime_error(fmt::format(
        "--time-scale {}: --radio gnuradio runs in real time only (its PHY's samples are "
        "paced by the wall clock); allowed: 1",
        options.time_scale));
  }
  if (options.radio == "gnuradio" && !options.capture.empty()) {
    throw std::runtime_error(
        "--pcap: the testbed's air writes the capture, and --radio gnuradio has none; allowed "
        "with --radio virtual only");
  }
  if (!options.capture.empty()) check_output_path(options.capture, "--pcap", PathKind::capture);
  if (options.radio == "gnuradio") prepare_gnuradio_module();
  const Sweep sweep = load_sweep(options.file, options.overrides);
  store::ExperimentRecord experiment;
  std::vector<std::pair<SweepPoint, RunScenario>> points;
  for (const SweepPoint& point : sweep.points) {
    std::vector<std::string> assignments = options.overrides;
    for (const std::string& a : point.assignments()) assignments.push_back(a);
    points.emplace_back(point, load_run_scenario(options.file, assignments));
    const std::size_t loops = points.back().second.simulation.loops.size();
    if (loops > mac::wire_max_loop_id) {
      throw ConfigError(options.file, "network.loops",
                        fmt::format("{} loops; the testbed sends the wire format, whose loop ids "
                                    "are 1..{} (`ncsmac run` simulates more)",
                                    loops, mac::wire_max_loop_id));
    }
  }
  const RunScenario& first = points.front().second;
  experiment = store::ExperimentRecord{first.file.name,   first.file.description,
                                       options.file,      read_text(options.file),
                                       options.overrides, first.simulation.seed};
  store::ResultStore store(options.database.empty() ? ":memory:" : options.database, experiment);

  g_stop_requested = false;
  std::signal(SIGINT, request_testbed_stop);
  std::signal(SIGTERM, request_testbed_stop);
  struct RestoreSignals {
    ~RestoreSignals() {
      std::signal(SIGINT, SIG_DFL);
      std::signal(SIGTERM, SIG_DFL);
    }
  } restore;

  TestbedTiming total;
  std::optional<RealTimeAssessment> worst;  // of the repetitions run now
  std::size_t total_repetitions = 0;
  for (const auto& [point, scenario] : points) total_repetitions += scenario.repetitions;
  std::size_t done = 0;
  const auto started = std::chrono::steady_clock::now();
  for (const auto& [point, scenario] : points) {
    store.add_point(experiment::point_record(point, scenario));
    const std::vector<std::uint64_t> finished = store.finished_repetitions(point.index);
    std::vector<std::string> assignments = options.overrides;
    for (const std::string& a : point.assignments()) assignments.push_back(a);
    for (std::uint64_t r = 0; r < scenario.repetitions; ++r) {
      if (std::binary_search(finished.begin(), finished.end(), r)) {
        ++done;
        continue;
      }
      RepetitionRun run =
          run_repetition(options, assignments, scenario, r, point.label, total_repetitions, done,
                         capture_path(options.capture, total_repetitions, point.index, r));
      store.add_repetition(point.index, run.result,
                           {scenario.trace_steps.first, scenario.trace_steps.last});
      store_timing(store, point.index, r, run.timing);
      total.merge(run.timing);
      if (!worst || run.real_time.verdict > worst->verdict) worst = run.real_time;
      ++done;
      if (!options.quiet) {
        const double elapsed_s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
        std::cerr << experiment::progress_text(done, total_repetitions, elapsed_s, false) << '\n';
      }
    }
  }
  if (own_work_dir) fs::remove_all(options.work_dir);
  print_store_report(store, false, std::cout);
  print_timing_report(total, std::cout);
  if (worst && worst->verdict == RealTimeVerdict::kept) {
    std::cout << worst->text() << '\n';
  } else if (worst) {
    std::cerr << "warning: " << worst->text() << '\n';
  }
}

}  // namespace

void add_testbed_command(CLI::App& app) {
  auto options = std::make_shared<TestbedOptions>();
  CLI::App* command = app.add_subcommand("testbed",
                                         "Run a scenario on the real-time testbed: one process per "
                                         "plant, controller and radio over local UDP");
  command->add_option("file", options->file, "Scenario file (TOML), as for `ncsmac run`")
      ->required();
  command->add_option("--set", options->overrides, "Override a scenario value: dotted.key=value")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  command->add_option(
      "--db", options->database,
      "Store every repetition in this SQLite file (the format of `ncsmac run --db`)");
  command->add_option(
      "--time-scale", options->time_scale,
      "Run scenario time S >= 1 times faster than real time: every duration of the scenario "
      "(T_s, slot, airtime, poll timeout, delays) lasts 1/S in real time; the KPIs are in scenario "
      "time")
      ->check(CLI::Range(1.0, 1e6));
  command->add_option(
      "--address", options->address,
      "IP address every process binds (default 127.0.0.1; anything else must be asked for)");
  command
      ->add_option("--log-level", options->log_level, "The processes' spdlog level (default warn)")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
  command->add_option("--work-dir", options->work_dir,
                      "Where the processes write their reports (default: a temporary directory)");
  command->add_option("--pcap", options->capture,
                      "Write every frame on the air with its time and outcome to this pcap file "
                      "(one per repetition when there are several: FILE-p<point>-r<rep>.pcap)");
  command->add_option(
      "--loops-per-process", options->loops_per_process,
      "Grouped mode: each plant, controller and radio process serves this many loops (default: "
      "1 up to N = 15, beyond it N/4 rounded up, four processes per role)")
      ->check(CLI::PositiveNumber);
  command
      ->add_option("--radio", options->radio,
                   "The radios: virtual (the testbed's air, gateway and radio processes; "
                   "default) or gnuradio (the GNU Radio module's virtual_air flowgraph over the "
                   "sample-level channel, docs/radios.md)")
      ->check(CLI::IsMember({"virtual", "gnuradio"}));
  add_real_time_options(*command, options->rt_priority, options->spin_us);
  command->add_flag("--quiet", options->quiet, "No progress output");
  command->callback([options] { run_testbed(*options); });
}

}  // namespace ncsmac::cli
