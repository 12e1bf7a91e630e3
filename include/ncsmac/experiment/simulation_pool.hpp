// Threads that simulate the (point, repetition) tasks handed to them one at a time, for a
// driver loop that also has other work (a distributed run's coordinator or worker waits for
// messages between outcomes, docs/mpi.md). Tasks are pushed and outcomes taken on the
// driver's thread; simulations run on the pool's threads. Each outcome is what
// sim::simulate gave for its task, so it does not depend on the thread count or order.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "ncsmac/experiment/task_runner.hpp"
#include "ncsmac/sim/run_result.hpp"

namespace ncsmac::experiment {

struct TaskOutcome {
  enum class Kind : std::uint8_t {
    result,     // the simulation ran to its end: `result`
    failed,     // the simulation threw: `error`
    abandoned,  // stop() ended the running simulation half-way: nothing of it is kept
    unstarted,  // stop() came before the task started
  };
  Kind kind = Kind::result;
  std::size_t point = 0;
  std::uint64_t repetition = 0;
  std::optional<sim::RunResult> result;
  std::string error;
};

class SimulationPool {
 public:
  // threads = 0: one per hardware thread.
  explicit SimulationPool(std::size_t threads);
  // Stops and joins the threads (running simulations are abandoned).
  ~SimulationPool();
  SimulationPool(const SimulationPool&) = delete;
  SimulationPool& operator=(const SimulationPool&) = delete;

  std::size_t threads() const { return threads_.size(); }
  // Queues a task; its config must outlive the pool.
  void push(const RunTask& task);
  // Running simulations end within a sampling period of simulated time (abandoned), queued
  // tasks come back unstarted, and pushed ones after this too.
  void stop();
  // Tasks pushed whose outcomes were not yet taken.
  std::size_t in_flight() const { return in_flight_; }
  // The next outcome if one is ready.
  std::optional<TaskOutcome> take();
  // Blocks until an outcome is ready or `timeout` passes.
  void wait(std::chrono::microseconds timeout);

 private:
  void work();

  std::mutex lock_;
  std::condition_variable task_ready_;
  std::condition_variable outcome_ready_;
  std::deque<RunTask> tasks_;
  std::deque<TaskOutcome> outcomes_;
  std::atomic<bool> stop_{false};
  bool closing_ = false;
  std::size_t in_flight_ = 0;  // the driver's count: pushed, not yet taken
  std::vector<std::thread> threads_;
};

}  // namespace ncsmac::experiment
