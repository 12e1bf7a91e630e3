// The pool a distributed run's ranks simulate on: each outcome is sim::simulate of its task at
// any thread count, a failing simulation comes back with its error, and a stop abandons the
// running tasks promptly and returns the queued ones unstarted.
#include "ncsmac/experiment/simulation_pool.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <map>
#include <stdexcept>
#include <thread>

#include "ncsmac/sim/simulator.hpp"
#include "sim/sim_test_support.hpp"

namespace ncsmac::experiment {
namespace {

using Kind = TaskOutcome::Kind;

sim::SimulationConfig short_config(const std::string& name, std::size_t loops, Step steps = 150) {
  sim::SimulationConfig config = sim::testing::make_config(loops, sim::testing::spec_of(name), "lab");
  config.step_count = steps;
  config.window = EvaluationWindow{11, 149};
  return config;
}

// Takes outcomes until none is in flight.
std::vector<TaskOutcome> drain(SimulationPool& pool) {
  std::vector<TaskOutcome> outcomes;
  while (pool.in_flight() > 0) {
    if (std::optional<TaskOutcome> outcome = pool.take()) {
      outcomes.push_back(std::move(*outcome));
    } else {
      pool.wait(std::chrono::milliseconds(10));
    }
  }
  return outcomes;
}

TEST(SimulationPool, EveryOutcomeIsSimulateOfItsTaskAtAnyThreadCount) {
  const sim::SimulationConfig a = short_config("wifresh", 4);
  const sim::SimulationConfig b = short_config("adra", 3);
  for (const std::size_t threads : {1u, 3u}) {
    SCOPED_TRACE("threads = " + std::to_string(threads));
    SimulationPool pool(threads);
    EXPECT_EQ(pool.threads(), threads);
    for (std::uint64_t r = 0; r < 3; ++r) {
      pool.push({0, &a, r});
      pool.push({1, &b, r});
    }
    EXPECT_EQ(pool.in_flight(), 6u);
    std::map<std::pair<std::size_t, std::uint64_t>, TaskOutcome> outcomes;
    for (TaskOutcome& o : drain(pool)) outcomes.emplace(std::make_pair(o.point, o.repetition), std::move(o));
    ASSERT_EQ(outcomes.size(), 6u);
    for (const auto& [key, outcome] : outcomes) {
      ASSERT_EQ(outcome.kind, Kind::result);
      ASSERT_TRUE(outcome.result.has_value());
      sim::testing::expect_identical(*outcome.result, sim::simulate(key.first == 0 ? a : b, key.second));
    }
  }
}

TEST(SimulationPool, AFailingSimulationComesBackWithItsError) {
  sim::SimulationConfig bad = short_config("round_robin", 3);
  bad.make_node = [](mac::LoopId, RandomStream) -> std::unique_ptr<mac::NodeMac> {
    throw std::runtime_error("no radio");
  };
  SimulationPool pool(1);
  pool.push({4, &bad, 9});
  const std::vector<TaskOutcome> outcomes = drain(pool);
  ASSERT_EQ(outcomes.size(), 1u);
  EXPECT_EQ(outcomes[0].kind, Kind::failed);
  EXPECT_EQ(outcomes[0].point, 4u);
  EXPECT_EQ(outcomes[0].repetition, 9u);
  EXPECT_EQ(outcomes[0].error, "no radio");
  EXPECT_FALSE(outcomes[0].result.has_value());
}

TEST(SimulationPool, AStopAbandonsTheRunningTaskAndReturnsTheQueuedOnesUnstarted) {
  // A run of 10^8 steps would take the thread hours; the stop reaches it within a sampling
  // period of simulated time, so 10 s bounds a loaded host while a pool ignoring it fails.
  const sim::SimulationConfig endless = short_config("wifresh", 3, 100'000'000);
  SimulationPool pool(1);
  pool.push({0, &endless, 0});
  pool.push({0, &endless, 1});
  pool.push({0, &endless, 2});
  const auto start = std::chrono::steady_clock::now();
  // Half a second for the thread to take the first task, ample even on a loaded host.
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  pool.stop();
  pool.push({0, &endless, 3});  // after the stop: back at once, unstarted
  const std::vector<TaskOutcome> outcomes = drain(pool);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 10.0);
  std::map<std::uint64_t, Kind> kinds;
  for (const TaskOutcome& o : outcomes) kinds[o.repetition] = o.kind;
  ASSERT_EQ(kinds.size(), 4u);
  EXPECT_EQ(kinds[0], Kind::abandoned);
  EXPECT_EQ(kinds[1], Kind::unstarted);
  EXPECT_EQ(kinds[2], Kind::unstarted);
  EXPECT_EQ(kinds[3], Kind::unstarted);
}

TEST(SimulationPool, NothingPushedIsNothingInFlight) {
  SimulationPool pool(2);
  EXPECT_EQ(pool.in_flight(), 0u);
  EXPECT_FALSE(pool.take().has_value());
}

}  // namespace
}  // namespace ncsmac::experiment
