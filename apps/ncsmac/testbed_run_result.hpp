// One testbed repetition's result in the simulator's form (sim::RunResult), so that the
// result store, `ncsmac report` and the figure tools read it unchanged, from the reports of
// its processes: each loop's KPI means from its controller, the frame counters per loop from
// the air (as the simulator counts them at the gateway), the poll counters from the gateway.
// And the run's timing: every process's samples merged per quantity, its counters summed.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "ncsmac/sim/run_result.hpp"
#include "ncsmac/testbed/process_report.hpp"
#include "ncsmac/testbed/testbed_setup.hpp"

namespace ncsmac::cli {

// std::runtime_error when a controller's or the air's report is missing.
sim::RunResult testbed_run_result(const testbed::TestbedSetup& setup,
                                  const std::vector<testbed::ProcessReport>& reports);

// Overload: a process whose timer fired later than `overload_ns` (one sampling period in real
// time) could not keep real time; add() counts such timers in "role.overloaded_timers".
struct TestbedTiming {
  std::map<std::string, testbed::TimingSamples> timings;  // "role.quantity"
  std::map<std::string, std::uint64_t> counters;          // "role.counter", summed
  void add(const testbed::ProcessReport& report, std::int64_t overload_ns);
  void merge(const TestbedTiming& other);
};

}  // namespace ncsmac::cli
