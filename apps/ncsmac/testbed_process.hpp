// What the testbed's process subcommands (`plant`, `controller`, `radio`, `gateway`, `air`)
// share: their options, and the run of one process: load the scenario (with --set), build its
// TestbedSetup for --repetition, bind its port from --base-port, run its Asio loop from the
// epoch until it is done, SIGINT/SIGTERM, or a safety deadline (the run's length plus 10 s, so
// that no process outlives an orchestrator that died), then write its report (JSON) to
// --report, or to stdout without one. Logs go to stderr by spdlog, warnings only by default.
//
// Grouped mode (issue 14: "or grouped for large N"): a per-loop role given --loop FIRST and
// --last-loop LAST serves loops FIRST..LAST in one process: one instance of the role's
// per-loop class per loop, each on its own port of the layout, all on one Asio loop; the
// process is done when every instance is, and its report is a JSON array of the instances'
// reports (an object, as ungrouped, for a single loop).
#pragma once

#include <CLI/CLI.hpp>
#include <asio/io_context.hpp>
#include <asio/ip/address.hpp>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ncsmac/testbed/port_layout.hpp"
#include "ncsmac/testbed/process_report.hpp"
#include "ncsmac/testbed/testbed_clock.hpp"
#include "ncsmac/testbed/testbed_setup.hpp"

namespace ncsmac::cli {

struct TestbedProcessOptions {
  std::string file;
  std::vector<std::string> overrides;
  std::uint64_t repetition = 0;
  std::int64_t epoch_ns = 0;  // steady-clock ns; 0: now + 0.2 s (a process run by hand)
  std::string start_barrier;  // a StartBarrier's directory: announce, then await the epoch
  double time_scale = 1.0;
  std::uint16_t base_port = 0;
  std::string address;  // empty: loopback
  mac::LoopId loop = 0;
  mac::LoopId last_loop = 0;  // grouped mode: loops loop..last_loop; 0: loop alone
  std::string report_file;
  std::string log_level = "warn";
  int rt_priority = 0;            // SCHED_FIFO priority; 0: an ordinary process
  std::int64_t spin_us = 0;       // every timer wakes this early and busy-waits the rest
};

// What a role builds once everything is known: its process for `loop`, started; `done` says
// that instance has finished (a grouped process ends once every instance has said it).
struct TestbedProcessContext {
  asio::io_context& io;
  const testbed::TestbedSetup& setup;
  const testbed::TestbedClock& clock;
  const testbed::PortLayout& ports;
  const asio::ip::address& address;
  mac::LoopId loop;
  std::function<void()> done;
};
using ProcessReportFn = std::function<testbed::ProcessReport()>;
using MakeProcess = std::function<ProcessReportFn(const TestbedProcessContext& context)>;

// --rt-priority and --spin-us (the wakeup levers), on a process command or the orchestrator.
void add_real_time_options(CLI::App& command, int& rt_priority, std::int64_t& spin_us);

// Adds subcommand `name` with the shared options (and --loop when `per_loop`); returns it, for
// a role's own options.
CLI::App* add_testbed_process_command(CLI::App& app, const std::string& name,
                                 const std::string& description, bool per_loop, MakeProcess make);

}  // namespace ncsmac::cli
