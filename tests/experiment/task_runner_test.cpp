// The task pool of a sweep: results independent of threads, a failing point reported once
// while the others finish, a stop request that keeps finished work, callback errors.
#include "ncsmac/experiment/task_runner.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <chrono>
#include <map>
#include <thread>
#include <stdexcept>

#include "ncsmac/sim/simulator.hpp"
#include "sim/sim_test_support.hpp"

namespace ncsmac::experiment {
namespace {


sim::SimulationConfig short_config(const std::string& name, std::size_t loops) {
  sim::SimulationConfig config = sim::testing::make_config(loops, sim::testing::spec_of(name), "lab");
  config.step_count = 150;
  config.window = EvaluationWindow{11, 149};
  return config;
}

std::vector<RunTask> tasks_of(const std::vector<const sim::SimulationConfig*>& configs, std::uint64_t reps) {
  std::vector<RunTask> tasks;
  for (std::size_t p = 0; p < configs.size(); ++p) {
    for (std::uint64_t r = 0; r < reps; ++r) tasks.push_back({p, configs[p], r});
  }
  return tasks;
}

TEST(TaskRunner, EveryTaskIsSimulateOfItsPointAndRepetitionAtAnyThreadCount) {
  const sim::SimulationConfig a = short_config("pmef", 4);
  const sim::SimulationConfig b = short_config("slotted_aloha", 3);
  const std::vector<RunTask> tasks = tasks_of({&a, &b}, 3);
  const std::atomic<bool> stop{false};
  for (const std::size_t threads : {1u, 2u, 3u}) {
    SCOPED_TRACE("threads = " + std::to_string(threads));
    std::map<std::pair<std::size_t, std::uint64_t>, sim::RunResult> results;
    std::size_t last_progress = 0;
    TaskCallbacks callbacks;
    callbacks.on_result = [&](std::size_t point, sim::RunResult r) { results[{point, r.repetition}] = std::move(r); };
    callbacks.on_progress = [&](std::size_t finished, std::size_t total) {
      EXPECT_EQ(finished, last_progress + 1);
      EXPECT_EQ(total, tasks.size());
      last_progress = finished;
    };
    const RunSummary summary = run_tasks(tasks, threads, stop, callbacks);
    EXPECT_FALSE(summary.stopped);
    EXPECT_EQ(summary.finished, tasks.size());
    ASSERT_EQ(results.size(), tasks.size());
    for (const RunTask& t : tasks) {
      sim::testing::expect_identical(results.at({t.point, t.repetition}), sim::simulate(*t.config, t.repetition));
    }
  }
}

TEST(TaskRunner, AFailingPointIsReportedOnceAndTheOthersFinish) {
  const sim::SimulationConfig good = short_config("round_robin", 3);
  sim::SimulationConfig bad = good;
  bad.make_node = [](mac::LoopId, RandomStream) -> std::unique_ptr<mac::NodeMac> {
    throw std::runtime_error("no radio");
  };
  const std::vector<RunTask> tasks = tasks_of({&good, &bad, &good}, 4);
  const std::atomic<bool> stop{false};
  std::vector<std::size_t> result_points;
  std::vector<std::string> failures;
  TaskCallbacks callbacks;
  callbacks.on_result = [&](std::size_t point, sim::RunResult) { result_points.push_back(point); };
  callbacks.on_failure = [&](std::size_t point, const std::string& error) {
    failures.push_back(std::to_string(point) + ": " + error);
  };
  const RunSummary summary = run_tasks(tasks, 2, stop, callbacks);
  EXPECT_EQ(summary.finished, tasks.size());
  EXPECT_THAT(failures, ::testing::ElementsAre("1: no radio"));
  EXPECT_EQ(std::count(result_points.begin(), result_points.end(), 0u), 4);
  EXPECT_EQ(std::count(result_points.begin(), result_points.end(), 2u), 4);
  EXPECT_EQ(std::count(result_points.begin(), result_points.end(), 1u), 0);
}

TEST(TaskRunner, AStopRequestStartsNoNewTaskAndReportsTheFinishedOnes) {
  // Whole 30 s runs: all 400 would take the pool far longer than reporting five takes.
  sim::SimulationConfig config = short_config("wifresh", 3);
  config.step_count = 3000;
  config.window = EvaluationWindow{501, 2500};
  const std::vector<RunTask> tasks = tasks_of({&config}, 400);
  std::atomic<bool> stop{false};
  std::size_t results = 0;
  TaskCallbacks callbacks;
  callbacks.on_result = [&](std::size_t, sim::RunResult) {
    if (++results == 5) stop = true;
  };
  const RunSummary summary = run_tasks(tasks, 2, stop, callbacks);
  EXPECT_TRUE(summary.stopped);
  // Tasks that had finished before the request (waiting in the queue) are still reported;
  // how many depends on thread timing, but not all 400 can have run.
  EXPECT_GE(results, 5u);
  EXPECT_LT(results, tasks.size());
  EXPECT_EQ(summary.finished, results);
}

TEST(TaskRunner, AStopRequestEndsRunningSimulationsPromptlyAndReportsNoneOfThem) {
  // Two runs of 10^8 steps would take the pool hours; the stop, raised 100 ms in, reaches
  // them within one sampling period of simulated time (microseconds of CPU), so 10 s is a
  // bound a loaded 2-core host meets by far while a simulator ignoring the flag fails it.
  sim::SimulationConfig config = short_config("wifresh", 3);
  config.step_count = 100'000'000;
  config.window = EvaluationWindow{11, 149};
  const std::vector<RunTask> tasks = tasks_of({&config}, 2);
  std::atomic<bool> stop{false};
  std::size_t results = 0;
  std::size_t failures = 0;
  TaskCallbacks callbacks;
  callbacks.on_result = [&](std::size_t, sim::RunResult) { ++results; };
  callbacks.on_failure = [&](std::size_t, const std::string&) { ++failures; };
  const auto start = std::chrono::steady_clock::now();
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    stop = true;
  });
  const RunSummary summary = run_tasks(tasks, 2, stop, callbacks);
  stopper.join();
  const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(elapsed_s, 10.0);
  EXPECT_TRUE(summary.stopped);
  EXPECT_EQ(summary.abandoned, 2u);
  EXPECT_EQ(summary.finished, 0u);
  EXPECT_EQ(results, 0u);
  EXPECT_EQ(failures, 0u);
}

TEST(TaskRunner, AStopRequestBeforeTheStartRunsNothing) {
  const sim::SimulationConfig config = short_config("wifresh", 3);
  const std::atomic<bool> stop{true};
  std::size_t results = 0;
  TaskCallbacks callbacks;
  callbacks.on_result = [&](std::size_t, sim::RunResult) { ++results; };
  const RunSummary summary = run_tasks(tasks_of({&config}, 10), 2, stop, callbacks);
  EXPECT_TRUE(summary.stopped);
  EXPECT_EQ(results, 0u);
}

TEST(TaskRunner, ACallbackErrorStopsThePoolAndIsRethrown) {
  const sim::SimulationConfig config = short_config("mef", 3);
  const std::vector<RunTask> tasks = tasks_of({&config}, 20);
  const std::atomic<bool> stop{false};
  TaskCallbacks callbacks;
  callbacks.on_result = [](std::size_t, sim::RunResult) { throw std::runtime_error("disk full"); };
  EXPECT_THAT([&] { run_tasks(tasks, 2, stop, callbacks); },
              ::testing::ThrowsMessage<std::runtime_error>(::testing::HasSubstr("disk full")));
}

TEST(TaskRunner, NoTasksIsNothingToDo) {
  const std::atomic<bool> stop{false};
  const RunSummary summary = run_tasks({}, 0, stop, {});
  EXPECT_EQ(summary.finished, 0u);
  EXPECT_FALSE(summary.stopped);
}

}  // namespace
}  // namespace ncsmac::experiment
