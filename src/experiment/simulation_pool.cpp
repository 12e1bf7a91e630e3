#include "ncsmac/experiment/simulation_pool.hpp"

#include <algorithm>
#include <exception>

#include "ncsmac/sim/simulator.hpp"

namespace ncsmac::experiment {

SimulationPool::SimulationPool(std::size_t threads) {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  threads_.reserve(threads);
  for (std::size_t t = 0; t < threads; ++t) threads_.emplace_back([this] { work(); });
}

SimulationPool::~SimulationPool() {
  stop();
  {
    const std::lock_guard guard(lock_);
    closing_ = true;
  }
  task_ready_.notify_all();
  for (std::thread& thread : threads_) thread.join();
}

void SimulationPool::push(const RunTask& task) {
  ++in_flight_;
  {
    const std::lock_guard guard(lock_);
    if (stop_) {
      outcomes_.push_back({TaskOutcome::Kind::unstarted, task.point, task.repetition, std::nullopt, {}});
      outcome_ready_.notify_all();
      return;
    }
    tasks_.push_back(task);
  }
  task_ready_.notify_one();
}

void SimulationPool::stop() {
  const std::lock_guard guard(lock_);
  stop_ = true;
  for (const RunTask& task : tasks_) {
    outcomes_.push_back({TaskOutcome::Kind::unstarted, task.point, task.repetition, std::nullopt, {}});
  }
  tasks_.clear();
  outcome_ready_.notify_all();
}

std::optional<TaskOutcome> SimulationPool::take() {
  const std::lock_guard guard(lock_);
  if (outcomes_.empty()) return std::nullopt;
  TaskOutcome outcome = std::move(outcomes_.front());
  outcomes_.pop_front();
  --in_flight_;
  return outcome;
}

void SimulationPool::wait(std::chrono::microseconds timeout) {
  std::unique_lock guard(lock_);
  outcome_ready_.wait_for(guard, timeout, [&] { return !outcomes_.empty(); });
}

void SimulationPool::work() {
  for (;;) {
    RunTask task;
    {
      std::unique_lock guard(lock_);
      task_ready_.wait(guard, [&] { return closing_ || !tasks_.empty(); });
      if (tasks_.empty()) return;
      task = tasks_.front();
      tasks_.pop_front();
    }
    TaskOutcome outcome{TaskOutcome::Kind::result, task.point, task.repetition, std::nullopt, {}};
    try {
      outcome.result = sim::simulate(*task.config, task.repetition, stop_);
    } catch (const sim::SimulationStopped&) {
      outcome.kind = TaskOutcome::Kind::abandoned;
    } catch (const std::exception& e) {
      outcome.kind = TaskOutcome::Kind::failed;
      outcome.error = e.what();
      if (outcome.error.empty()) outcome.error = "unknown error";
    }
    const std::lock_guard guard(lock_);
    outcomes_.push_back(std::move(outcome));
    outcome_ready_.notify_all();
  }
}

}  // namespace ncsmac::experiment
