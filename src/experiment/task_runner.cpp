#include "ncsmac/experiment/task_runner.hpp"

#include <algorithm>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>

#include "ncsmac/sim/simulator.hpp"

namespace ncsmac::experiment {
namespace {

struct Outcome {
  std::size_t point = 0;
  std::optional<sim::RunResult> result;  // nullopt: failed, skipped or abandoned
  std::string error;                     // non-empty: failed
  bool abandoned = false;                // stopped half-way by `stop`: not reported
};

}  // namespace

RunSummary run_tasks(const std::vector<RunTask>& tasks, std::size_t threads,
                     const std::atomic<bool>& stop, const TaskCallbacks& callbacks) {
  RunSummary summary;
  if (tasks.empty()) return summary;
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  threads = std::min(threads, tasks.size());

  std::size_t points = 0;
  for (const RunTask& t : tasks) points = std::max(points, t.point + 1);
  std::vector<std::atomic<bool>> point_failed(points);
  std::atomic<bool> abort{false};
  std::atomic<std::size_t> next{0};
  std::mutex lock;
  std::condition_variable ready;
  std::deque<Outcome> outcomes;
  std::size_t running_workers = threads;

  const auto worker = [&] {
    while (!stop.load() && !abort.load()) {
      const std::size_t index = next++;
      if (index >= tasks.size()) break;
      const RunTask& task = tasks[index];
      Outcome outcome{task.point, std::nullopt, {}};
      if (!point_failed[task.point].load()) {
        try {
          outcome.result = sim::simulate(*task.config, task.repetition, stop);
        } catch (const sim::SimulationStopped&) {
          outcome.abandoned = true;
        } catch (const std::exception& e) {
          outcome.error = e.what();
          if (outcome.error.empty()) outcome.error = "unknown error";
          point_failed[task.point] = true;
        }
      }
      const std::lock_guard guard(lock);
      outcomes.push_back(std::move(outcome));
      ready.notify_one();
    }
    const std::lock_guard guard(lock);
    --running_workers;
    ready.notify_one();
  };
  std::vector<std::thread> pool;
  for (std::size_t t = 0; t < threads; ++t) pool.emplace_back(worker);

  std::exception_ptr callback_failure;
  std::vector<bool> failure_reported(points, false);
  for (;;) {
    std::unique_lock guard(lock);
    ready.wait(guard, [&] { return !outcomes.empty() || running_workers == 0; });
    if (outcomes.empty()) break;
    Outcome outcome = std::move(outcomes.front());
    outcomes.pop_front();
    guard.unlock();
    if (callback_failure) continue;  // drain; nothing more is reported
    if (outcome.abandoned) {
      ++summary.abandoned;
      continue;
    }
    try {
      if (outcome.result) {
        if (callbacks.on_result) callbacks.on_result(outcome.point, std::move(*outcome.result));
      } else if (!outcome.error.empty() && !failure_reported[outcome.point]) {
        failure_reported[outcome.point] = true;
        if (callbacks.on_failure) callbacks.on_failure(outcome.point, outcome.error);
      }
      ++summary.finished;
      if (callbacks.on_progress) callbacks.on_progress(summary.finished, tasks.size());
    } catch (...) {
      callback_failure = std::current_exception();
      abort = true;
    }
  }
  for (std::thread& thread : pool) thread.join();
  if (callback_failure) std::rethrow_exception(callback_failure);
  summary.stopped = summary.finished < tasks.size();
  return summary;
}

}  // namespace ncsmac::experiment
