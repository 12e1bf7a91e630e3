// Runs the repetitions of every point of a sweep on a pool of threads. Each task is one
// (point, repetition) simulation and depends on nothing else, so results do not depend on
// the thread count or the order they finish in. Results, failures and progress reach the
// caller on the calling thread (so it can write them to a store without locks).
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "ncsmac/sim/run_result.hpp"
#include "ncsmac/sim/simulation_config.hpp"

namespace ncsmac::experiment {

struct RunTask {
  std::size_t point = 0;
  const sim::SimulationConfig* config = nullptr;
  std::uint64_t repetition = 0;
};

struct TaskCallbacks {
  std::function<void(std::size_t point, sim::RunResult result)> on_result;
  // Once per point whose repetition threw; its remaining repetitions are skipped.
  std::function<void(std::size_t point, const std::string& error)> on_failure;
  // After every finished or skipped task: finished, total.
  std::function<void(std::size_t finished, std::size_t total)> on_progress;
};

struct RunSummary {
  std::size_t finished = 0;   // tasks that ran to their end (successfully or not) or were skipped
  std::size_t abandoned = 0;  // tasks `stop` ended half-way: neither reported nor finished
  bool stopped = false;       // `stop` ended the run before every task had finished
};

// threads = 0: one per hardware thread. When `stop` becomes true no new task starts and the
// running simulations end within one sampling period of simulated time
// (sim::SimulationStopped); those are abandoned, never reported, so a caller keeps only whole
// repetitions. An exception from a callback stops the pool and is rethrown after the running
// tasks end.
RunSummary run_tasks(const std::vector<RunTask>& tasks, std::size_t threads,
                     const std::atomic<bool>& stop, const TaskCallbacks& callbacks);

}  // namespace ncsmac::experiment
