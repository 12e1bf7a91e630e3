#include "testbed_process.hpp"

#include <fmt/format.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <asio/signal_set.hpp>
#include <asio/steady_timer.hpp>
#include <fstream>
#include <iostream>

#include "ncsmac/core/config_error.hpp"
#include "ncsmac/scenario/run_scenario.hpp"
#include "ncsmac/testbed/udp_endpoint.hpp"
#include "process_report_json.hpp"
#include "testbed_scenario.hpp"

namespace ncsmac::cli {
namespace {

constexpr std::int64_t kUnattendedStartNs = 200'000'000;
constexpr std::int64_t kDeadlineMarginNs = 10'000'000'000;

void run_process(const TestbedProcessOptions& options, const std::string& role, bool per_loop,
                 const MakeProcess& make) {
  auto logger = spdlog::stderr_color_mt(
      fmt::format("{}{}", role, per_loop ? std::to_string(options.loop) : ""));
  spdlog::set_default_logger(logger);
  spdlog::set_level(spdlog::level::from_str(options.log_level));
  const RunScenario scenario = load_run_scenario(options.file, options.overrides);
  const testbed::TestbedSetup setup = testbed_setup(scenario, options.repetition);
  if (per_loop && (options.loop == 0 || options.loop > setup.loop_count())) {
    throw ConfigError(
        options.file, "--loop",
        fmt::format("loop {}: allowed is 1..{} (network.loops)", options.loop, setup.loop_count()));
  }
  if (options.base_port == 0)
    throw ConfigError(options.file, "--base-port",
                      "required: the first port of the run's layout, 1..65535");
  const std::int64_t epoch = options.epoch_ns != 0
                                 ? options.epoch_ns
                                 : testbed::TestbedClock::steady_now_ns() + kUnattendedStartNs;
  const testbed::TestbedClock clock(epoch, options.time_scale);
  const testbed::PortLayout ports(options.base_port, setup.loop_count());
  const asio::ip::address address = testbed::endpoint_address(options.address);

  asio::io_context io;
  bool done = false;
  const ProcessReportFn report =
      make(TestbedProcessContext{io, setup, clock, ports, address, options.loop, [&] {
                                   done = true;
                                   io.stop();
                                 }});
  asio::signal_set signals(io, SIGINT, SIGTERM);
  signals.async_wait([&](std::error_code error, int signal_number) {
    if (error) return;
    spdlog::info("{}: signal {}, stopping", role, signal_number);
    io.stop();
  });
  asio::steady_timer deadline(io);
  deadline.expires_at(clock.to_steady(setup.step_count * setup.sample_period) +
                      std::chrono::nanoseconds(kDeadlineMarginNs));
  deadline.async_wait([&](std::error_code error) {
    if (error) return;
    spdlog::warn("{}: past the run's end and no stop came; stopping", role);
    io.stop();
  });
  spdlog::info("{}: started, epoch {} ns, time scale {}", role, epoch, options.time_scale);
  io.run();
  spdlog::info("{}: {}", role, done ? "done" : "stopped");
  const std::string text = report_json(report()).dump();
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
  if (per_loop) command->add_option("--loop", options->loop, "The loop, 1..N")->required();
  command->add_option("--report", options->report_file,
                      "Write the report (JSON) here at the end (default: stdout)");
  command
      ->add_option("--log-level", options->log_level,
                   "spdlog level: trace, debug, info, warn, error, off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
  command->callback(
      [options, name, per_loop, make] { run_process(*options, name, per_loop, make); });
  return command;
}

}  // namespace ncsmac::cli
