#include "testbed_process.hpp"

#include <fmt/format.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <algorithm>

#include <asio/signal_set.hpp>
#include <asio/steady_timer.hpp>
#include <fstream>
#include <iostream>
#include <thread>

#include "ncsmac/core/config_error.hpp"
#include "ncsmac/scenario/run_scenario.hpp"
#include "ncsmac/testbed/real_time_priority.hpp"
#include "ncsmac/testbed/real_time_timer.hpp"
#include "ncsmac/testbed/udp_endpoint.hpp"
#include "process_report_json.hpp"
#include "start_barrier.hpp"
#include "testbed_scenario.hpp"

namespace ncsmac::cli {
namespace {

constexpr std::int64_t kUnattendedStartNs = 200'000'000;
constexpr std::int64_t kDeadlineMarginNs = 10'000'000'000;
constexpr std::chrono::milliseconds kBarrierTimeout{120'000};

// Loops first..last of a per-loop role (one loop unless --last-loop groups them), checked
// against the scenario's N.
std::pair<mac::LoopId, mac::LoopId> served_loops(const TestbedProcessOptions& options,
                                                 std::size_t loop_count) {
  if (options.loop == 0 || options.loop > loop_count) {
    throw ConfigError(options.file, "--loop",
                      fmt::format("loop {}: allowed is 1..{} (network.loops)", options.loop,
                                  loop_count));
  }
  const mac::LoopId last = options.last_loop == 0 ? options.loop : options.last_loop;
  if (last < options.loop || last > loop_count) {
    throw ConfigError(options.file, "--last-loop",
                      fmt::format("loop {}: allowed is {}..{} (from --loop to network.loops)",
                                  last, options.loop, loop_count));
  }
  return {options.loop, last};
}

void run_process(const TestbedProcessOptions& options, const std::string& role, bool per_loop,
                 const MakeProcess& make) {
  // First, so that loading the scenario (and binding) before the epoch runs at that priority
  // too: under load, 2 + 3N processes starting at once are what makes the first instants late.
  testbed::set_real_time_priority(options.rt_priority);
  testbed::RealTimeTimer::set_spin_margin(options.spin_us * 1000);
  const std::string name =
      !per_loop ? role
      : options.last_loop == 0 || options.last_loop == options.loop
          ? fmt::format("{}{}", role, options.loop)
          : fmt::format("{}{}-{}", role, options.loop, options.last_loop);
  auto logger = spdlog::stderr_color_mt(name);
  spdlog::set_default_logger(logger);
  spdlog::set_level(spdlog::level::from_str(options.log_level));
  const RunScenario scenario = load_run_scenario(options.file, options.overrides);
  const testbed::TestbedSetup setup = testbed_setup(scenario, options.repetition);
  const auto [first_loop, last_loop] =
      per_loop ? served_loops(options, setup.loop_count()) : std::pair<mac::LoopId, mac::LoopId>{0, 0};
  if (options.base_port == 0)
    throw ConfigError(options.file, "--base-port",
                      "required: the first port of the run's layout, 1..65535");
  std::int64_t epoch = options.epoch_ns;
  if (!options.start_barrier.empty()) {
    const StartBarrier barrier(options.start_barrier);
    barrier.announce_ready(name);
    epoch = barrier.await_epoch(kBarrierTimeout);
  } else if (epoch == 0) {
    epoch = testbed::TestbedClock::steady_now_ns() + kUnattendedStartNs;
  }
  const testbed::TestbedClock clock(epoch, options.time_scale);
  const TimeNs run_end = setup.step_count * setup.sample_period;
  testbed::RealTimeTimer::set_measured_until(run_end);
  const testbed::PortLayout ports(options.base_port, setup.loop_count());
  const asio::ip::address address = testbed::endpoint_address(options.address);

  asio::io_context io;
  bool done = false;
  std::size_t running = static_cast<std::size_t>(last_loop - first_loop) + 1;
  std::vector<ProcessReportFn> reports;
  for (mac::LoopId loop = first_loop; loop <= last_loop; ++loop) {
    reports.push_back(make(TestbedProcessContext{io, setup, clock, ports, address, loop, [&] {
                                                   if (--running > 0) return;
                                                   done = true;
                                                   io.stop();
                                                 }}));
  }
  asio::signal_set signals(io, SIGINT, SIGTERM);
  signals.async_wait([&](std::error_code error, int signal_number) {
    if (error) return;
    spdlog::info("{}: signal {}, stopping", role, signal_number);
    io.stop();
  });
  asio::steady_timer deadline(io);
  deadline.expires_at(clock.to_steady(run_end) +
                      std::chrono::nanoseconds(kDeadlineMarginNs));
  deadline.async_wait([&](std::error_code error) {
    if (error) return;
    spdlog::warn("{}: past the run's end and no stop came; stopping", role);
    io.stop();
  });
  spdlog::info("{}: started, epoch {} ns, time scale {}", role, epoch, options.time_scale);
  // A process ready only after the epoch finds its first instants due at once: say by how much.
  const std::int64_t ready_after_epoch_ns =
      std::max<std::int64_t>(0, testbed::TestbedClock::steady_now_ns() - epoch);
  if (ready_after_epoch_ns > 0)
    spdlog::warn("{}: ready {:.1f} ms after the epoch", role,
                 static_cast<double>(ready_after_epoch_ns) / 1e6);
  io.run();
  spdlog::info("{}: {}", role, done ? "done" : "stopped");
  // A plant or controller done with its last instant writes its report only once every loop's
  // last instant has passed: its serialising and exit would otherwise delay the other loops'.
  if (done) std::this_thread::sleep_until(clock.to_steady(run_end));
  const auto with_start = [&](testbed::ProcessReport report) {
    report.counters["ready_after_epoch_us"] = static_cast<std::uint64_t>(ready_after_epoch_ns / 1000);
    return report_json(report);
  };
  nlohmann::json json;
  if (reports.size() == 1) {
    json = with_start(reports.front()());
  } else {
    json = nlohmann::json::array();
    for (const ProcessReportFn& report : reports) json.push_back(with_start(report()));
  }
  const std::string text = json.dump();
  if (options.report_file.empty()) {
    std::cout << text << '\n';
    return;
  }
  // Written beside, then renamed: the orchestrator never reads half a report.
  const std::string partial = options.report_file + ".part";
  {
    std::ofstream out(partial);
    if (!out) throw std::runtime_error(fmt::format("{}: cannot write the report", partial));
    out << text << '\n';
  }
  if (std::rename(partial.c_str(), options.report_file.c_str()) != 0) {
    throw std::runtime_error(fmt::format("{}: cannot rename to {}", partial, options.report_file));
  }
}

}  // namespace

void add_real_time_options(CLI::App& command, int& rt_priority, std::int64_t& spin_us) {
  command
      .add_option("--rt-priority", rt_priority,
                  "Run every timer's process as SCHED_FIFO at this priority, 1..99 (needs "
                  "CAP_SYS_NICE; default 0: an ordinary process)")
      ->check(CLI::Range(0, 99));
  command
      .add_option("--spin-us", spin_us,
                  "Wake every timer this many µs early and busy-wait the rest (default 0)")
      ->check(CLI::Range(std::int64_t{0}, std::int64_t{10'000}));
}

CLI::App* add_testbed_process_command(CLI::App& app, const std::string& name,
                                 const std::string& description, bool per_loop, MakeProcess make) {
  auto options = std::make_shared<TestbedProcessOptions>();
  CLI::App* command = app.add_subcommand(name, description);
  command->add_option("file", options->file, "Scenario file (TOML), as for `ncsmac run`")
      ->required();
  command->add_option("--set", options->overrides, "Override a scenario value: dotted.key=value")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  command->add_option("--repetition", options->repetition,
                      "Repetition index (its random streams), from 0");
  command->add_option("--epoch-ns", options->epoch_ns,
                      "Scenario time 0 as a steady-clock reading in ns (the orchestrator's); "
                      "default: 0.2 s from now");
  command->add_option("--start-barrier", options->start_barrier,
                      "Directory of the orchestrator's start barrier: once the scenario is "
                      "loaded, say ready there and wait for the epoch it writes");
  command
      ->add_option("--time-scale", options->time_scale,
                   "Run scenario time this many times faster than real time (>= 1)")
      ->check(CLI::Range(1.0, 1e6));
  command
      ->add_option("--base-port", options->base_port,
                   "First UDP port of the run's layout (testbed/port_layout.hpp)")
      ->required();
  command->add_option("--address", options->address,
                      "IP address of every endpoint (default 127.0.0.1)");
  if (per_loop) {
    command->add_option("--loop", options->loop, "The loop, 1..N (grouped: the first loop)")
        ->required();
    command->add_option("--last-loop", options->last_loop,
                        "Grouped mode: serve loops --loop..LAST in this one process");
  }
  command->add_option("--report", options->report_file,
                      "Write the report (JSON) here at the end (default: stdout)");
  command
      ->add_option("--log-level", options->log_level,
                   "spdlog level: trace, debug, info, warn, error, off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
  add_real_time_options(*command, options->rt_priority, options->spin_us);
  command->callback(
      [options, name, per_loop, make] { run_process(*options, name, per_loop, make); });
  return command;
}

}  // namespace ncsmac::cli
