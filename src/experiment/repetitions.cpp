#include "ncsmac/experiment/repetitions.hpp"

#include <atomic>
#include <optional>
#include <stdexcept>
#include <string>

#include "ncsmac/experiment/task_runner.hpp"

namespace ncsmac::experiment {

std::vector<sim::RunResult> run_repetitions(const sim::SimulationConfig& config,
                                            std::size_t repetitions, std::size_t threads,
                                            const ProgressCallback& progress) {
  // Task r is point r: each repetition is its own point, so a failure skips no other one.
  std::vector<RunTask> tasks(repetitions);
  for (std::size_t r = 0; r < repetitions; ++r) tasks[r] = RunTask{r, &config, r};
  std::vector<sim::RunResult> results(repetitions);
  std::optional<std::size_t> first_failed;
  std::string first_error;
  TaskCallbacks callbacks;
  callbacks.on_result = [&](std::size_t r, sim::RunResult result) {
    results[r] = std::move(result);
  };
  callbacks.on_failure = [&](std::size_t r, const std::string& error) {
    if (first_failed && *first_failed < r) return;
    first_failed = r;
    first_error = error;
  };
  callbacks.on_progress = progress;  // an empty callback stays empty: run_tasks skips it
  const std::atomic<bool> never_stop{false};
  run_tasks(tasks, threads, never_stop, callbacks);
  if (first_failed) {
    throw std::runtime_error("repetition " + std::to_string(*first_failed) + ": " + first_error);
  }
  return results;
}

}  // namespace ncsmac::experiment
