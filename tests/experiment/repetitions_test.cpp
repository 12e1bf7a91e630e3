// run_repetitions: results in repetition order, independent of the thread count.
#include "ncsmac/experiment/repetitions.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "ncsmac/sim/simulator.hpp"
#include "sim/sim_test_support.hpp"

namespace ncsmac::experiment {
namespace {

using sim::RunResult;
using sim::SimulationConfig;
using sim::simulate;
using sim::testing::all_protocols;
using sim::testing::expect_identical;
using sim::testing::make_config;
using sim::testing::spec_of;

SimulationConfig short_lab_config(const std::string& name) {
  SimulationConfig config = make_config(5, spec_of(name), "lab", {"easy", "mid", "hard"});
  config.step_count = 200;
  config.window = EvaluationWindow{21, 199};
  return config;
}

TEST(Repetitions, SameResultsForAnyThreadCount) {
  for (const std::string& name : all_protocols()) {
    SCOPED_TRACE(std::string(name));
    const SimulationConfig config = short_lab_config(name);
    const std::vector<RunResult> one = run_repetitions(config, 5, 1);
    for (const std::size_t threads : {2u, 4u}) {
      SCOPED_TRACE("threads = " + std::to_string(threads));
      const std::vector<RunResult> many = run_repetitions(config, 5, threads);
      ASSERT_EQ(many.size(), one.size());
      for (std::size_t r = 0; r < one.size(); ++r) expect_identical(one[r], many[r]);
    }
  }
}

TEST(Repetitions, RepetitionRIsSimulateOfR) {
  const SimulationConfig config = short_lab_config("adra");
  const std::vector<RunResult> runs = run_repetitions(config, 3, 2);
  ASSERT_EQ(runs.size(), 3u);
  for (std::size_t r = 0; r < runs.size(); ++r) {
    EXPECT_EQ(runs[r].repetition, r);
    expect_identical(runs[r], simulate(config, r));
  }
}

TEST(Repetitions, DifferentRepetitionsDiffer) {
  for (const std::string& name : all_protocols()) {
    SCOPED_TRACE(std::string(name));
    const std::vector<RunResult> runs = run_repetitions(short_lab_config(name), 3, 2);
    // Plant noise alone makes the costs differ; the lab's random phases and jitter the rest.
    EXPECT_NE(runs[0].network.mean_lqg_cost, runs[1].network.mean_lqg_cost);
    EXPECT_NE(runs[1].network.mean_lqg_cost, runs[2].network.mean_lqg_cost);
    EXPECT_NE(runs[0].network.mean_estimation_error_sq, runs[2].network.mean_estimation_error_sq);
  }
}

TEST(Repetitions, ZeroRepetitionsGiveNothing) {
  EXPECT_TRUE(run_repetitions(short_lab_config("aloha"), 0, 2).empty());
}

TEST(Repetitions, ProgressCountsEveryRepetition) {
  std::vector<std::size_t> seen;
  std::size_t total_seen = 0;
  run_repetitions(short_lab_config("aloha"), 5, 2,
                  [&](std::size_t finished, std::size_t total) {
                    seen.push_back(finished);
                    total_seen = total;
                  });
  EXPECT_EQ(seen, (std::vector<std::size_t>{1, 2, 3, 4, 5}));  // on the calling thread
  EXPECT_EQ(total_seen, 5u);
}

TEST(Repetitions, FailingRepetitionsThrowAfterTheOthersNamingTheFirst) {
  SimulationConfig config = short_lab_config("aloha");
  std::size_t finished = 0;
  config.loops.clear();  // every repetition throws std::invalid_argument
  try {
    run_repetitions(config, 4, 2, [&](std::size_t f, std::size_t) { finished = f; });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("repetition 0: ", 0), 0u) << e.what();
    EXPECT_GT(std::string(e.what()).size(), std::string("repetition 0: ").size());
  }
  EXPECT_EQ(finished, 4u);
}

}  // namespace
}  // namespace ncsmac::experiment
