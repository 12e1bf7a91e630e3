// Loops with their own sampling periods (sim/loop_timing.hpp) in the simulator: the grids, the
// windows taken in time, the KPIs in each loop's own steps, against closed forms; and a run whose
// loops all sample at one longer period against the same run with that period as the network's.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "ncsmac/sim/loop_timing.hpp"
#include "ncsmac/sim/simulator.hpp"
#include "sim/sim_test_support.hpp"

namespace ncsmac::sim {
namespace {

using testing::expect_identical;
using testing::loop_of;
using testing::spec_of;
using testing::standard_error;

constexpr DurationNs ms = kMillisecond;

// A scalar loop at 20 ms: x[t+1] = a x[t] + b u[t] + w, a = e^{0.1} (the zero-order hold of
// dx/dt = 5 x + u over 20 ms), Σ = 1, Q = 100, R = 1.
LoopSetup slow_loop() {
  const double a = std::exp(0.1);
  const LtiSystem system(Matrix::Constant(1, 1, a), Matrix::Constant(1, 1, (a - 1.0) / 5.0),
                         Matrix::Constant(1, 1, 1.0), Matrix::Constant(1, 1, 100.0),
                         Matrix::Constant(1, 1, 1.0));
  LoopSetup setup{"slow", system, design_lqr(system), std::nullopt, 20 * ms};
  return setup;
}

SimulationConfig config_of(std::vector<LoopSetup> loops, const std::string& protocol,
                           const std::string& preset, DurationNs period = 10 * ms) {
  SimulationConfig config;
  config.loops = std::move(loops);
  config.sample_period = period;
  const mac::ProtocolSpec spec = spec_of(protocol);
  EXPECT_TRUE(apply_preset(preset, spec, config));
  attach_protocol(spec, config);
  return config;
}

TEST(LoopTiming, TakesTheWindowInTime) {
  SimulationConfig config;
  config.loops = {loop_of("easy"), slow_loop()};
  EXPECT_EQ(loop_sample_period(config, 0), 10 * ms);
  EXPECT_EQ(loop_sample_period(config, 1), 20 * ms);
  EXPECT_EQ(loop_sample_periods(config), (std::vector<DurationNs>{10 * ms, 20 * ms}));
  EXPECT_EQ(loop_step_count(config, 0), 3000);
  EXPECT_EQ(loop_step_count(config, 1), 1500);
  // The paper's steps 501..2500 of 10 ms are 5.01 s .. 25.01 s: steps 251..1250 of 20 ms.
  EXPECT_EQ(loop_window(config, 1).first, 251);
  EXPECT_EQ(loop_window(config, 1).last, 1250);
  // 30 ms: instants 5.01 s (167 · 30 ms) .. 24.99 s (833 · 30 ms); 3000 · 10 ms = 1000 · 30 ms.
  EXPECT_EQ(window_at(config.window, 10 * ms, 30 * ms).first, 167);
  EXPECT_EQ(window_at(config.window, 10 * ms, 30 * ms).last, 833);
  config.loops[1].sample_period = 30 * ms;
  EXPECT_EQ(loop_step_count(config, 1), 1000);
  // A window of one network step holds no step of a loop at 20 ms (5.01 s .. 5.02 s).
  EXPECT_EQ(window_at(EvaluationWindow{501, 501}, 10 * ms, 20 * ms).length(), 0);
  // At the network's period nothing changes, and no loop has a period of its own.
  config.loops[1].sample_period = 10 * ms;
  EXPECT_TRUE(loop_sample_periods(config).empty());
  EXPECT_EQ(loop_window(config, 1).first, 501);
}

// RR on the ideal preset (aligned phases; a slot's data arrives before the next sampling
// instant), loops 1, 2 at 10 ms and 3, 4 at 20 ms, slot s to loop (s mod 4) + 1. Loops 1, 2 are
// served every 4 of their steps: AoI 1, 2, 3, 4, mean 2.5. Loop 3 is served in slots 2 + 4k, at
// its own step 1 + 2k, whose sample it sends at once; loop 4 in slots 3 + 4k with the sample of
// step 1 + 2k, taken one slot before. Both reach the controller before step 2 + 2k: their AoI in
// their own steps is 1, 2, 1, 2, ..., mean 1.5, MSE (MSE(1) + MSE(2)) / 2 = (1 + (1 + a²)) / 2
// (eq. MSEage). Over the window of 1000 of their steps (2000 of the others') every cycle is
// whole, so the means are exact.
TEST(LoopPeriods, RoundRobinGivesTheClosedFormAgeInEachLoopsOwnSteps) {
  SimulationConfig config =
      config_of({loop_of("easy"), loop_of("easy"), slow_loop(), slow_loop()}, "round_robin",
                "ideal");
  config.traced_loops = {3};
  const RunResult result = simulate(config, 0);
  const double a = std::exp(0.1);
  for (const std::size_t i : {0, 1}) {
    EXPECT_NEAR(result.loops[i].mean_aoi, 2.5, 1e-12);
    EXPECT_EQ(result.loops[i].max_aoi, 4);
    EXPECT_NEAR(result.loops[i].mean_mse, 2.5, 1e-12);  // A = 1: MSE(Δ) = Δ
  }
  for (const std::size_t i : {2, 3}) {
    EXPECT_NEAR(result.loops[i].mean_aoi, 1.5, 1e-12);
    EXPECT_EQ(result.loops[i].max_aoi, 2);
    EXPECT_NEAR(result.loops[i].mean_mse, (1.0 + (1.0 + a * a)) / 2.0, 1e-12);
  }
  EXPECT_NEAR(result.network.mean_aoi, 2.0, 1e-12);  // the loops weigh equally
  EXPECT_EQ(result.collisions, 0u);
  // Loop 3 ran its 1500 steps of 20 ms (30 s), its trace in its own steps.
  ASSERT_EQ(result.trace.size(), 1500u);
  EXPECT_EQ(result.trace.front().step, 0);
  EXPECT_EQ(result.trace.back().step, 1499);
  for (const TraceRow& row : result.trace) {
    if (row.step >= 2) {
      EXPECT_EQ(row.age, row.step % 2 == 0 ? 1 : 2) << row.step;
    }
  }
}

// The empirical ‖x − x̂‖² of the 20 ms loops, from their own plant noise, against the MSE the
// ages give: x − x̂ is w[t−1] at age 1 and a w[t−2] + w[t−1] at age 2, so its mean is
// (1 + (1 + a²)) / 2. Twenty repetitions of 1000 steps; 5 standard errors of the mean over
// repetitions (a false alarm about once in 10^6 runs for a near-normal mean).
TEST(LoopPeriods, EmpiricalErrorOfASlowLoopMeetsItsMse) {
  SimulationConfig config =
      config_of({loop_of("easy"), loop_of("easy"), slow_loop(), slow_loop()}, "round_robin",
                "ideal");
  const double a = std::exp(0.1);
  const double expected = (1.0 + (1.0 + a * a)) / 2.0;
  for (const std::size_t loop : {2, 3}) {
    std::vector<double> errors;
    double mean = 0;
    for (std::uint64_t r = 0; r < 20; ++r) {
      errors.push_back(simulate(config, r).loops[loop].mean_estimation_error_sq);
      mean += errors.back() / 20.0;
    }
    EXPECT_NEAR(mean, expected, 5 * standard_error(errors)) << "loop " << loop + 1;
  }
}

// Every loop at 20 ms on a 10 ms network runs each loop on its own grid; the same loops on a
// 20 ms network run in rounds. The two must agree bit for bit (the protocols whose machines do
// not read the network's period: the beacon schedule's MEF predicts with it).
TEST(LoopPeriods, OwnGridsAtOnePeriodEqualRounds) {
  for (const char* protocol : {"round_robin", "slotted_aloha", "adra", "aloha", "wifresh", "pmef"}) {
    SCOPED_TRACE(protocol);
    std::vector<LoopSetup> loops;
    for (const char* name : {"easy", "mid", "hard", "easy", "mid"}) {
      loops.push_back(loop_of(name));
      loops.back().sample_period = 20 * ms;
    }
    SimulationConfig own = config_of(loops, protocol, "lab", 10 * ms);
    own.traced_loops = {1, 4};
    ASSERT_FALSE(loop_sample_periods(own).empty());
    for (LoopSetup& loop : loops) loop.sample_period.reset();
    SimulationConfig rounds = config_of(loops, protocol, "lab", 20 * ms);
    rounds.step_count = 1500;
    rounds.window = EvaluationWindow{251, 1250};
    rounds.traced_loops = {1, 4};
    for (std::uint64_t r = 0; r < 2; ++r) expect_identical(simulate(own, r), simulate(rounds, r));
  }
}

// A loop's own period equal to the network's is no period of its own: the run is the one
// without (the digest test's runs stay as they were).
TEST(LoopPeriods, AnOwnPeriodEqualToTheNetworksChangesNothing) {
  std::vector<LoopSetup> loops = {loop_of("easy"), loop_of("hard"), loop_of("mid")};
  const SimulationConfig plain = config_of(loops, "pmef", "lab");
  for (LoopSetup& loop : loops) loop.sample_period = 10 * ms;
  const SimulationConfig explicit_periods = config_of(loops, "pmef", "lab");
  expect_identical(simulate(plain, 3), simulate(explicit_periods, 3));
}

}  // namespace
}  // namespace ncsmac::sim
