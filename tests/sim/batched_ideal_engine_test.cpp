// Tests for src/sim/batched_ideal_engine.cpp: for every configuration it accepts, its results
// equal the event engine's bit for bit (scheduled protocols and policies × N × seeds ×
// repetitions, stable and diverging loops); it refuses what it cannot replay; simulate() uses it
// through its cache, which tells configurations apart, and works from several threads.
#include "ncsmac/sim/batched_ideal_engine.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "ncsmac/sim/simulator.hpp"
#include "ncsmac/mac/policy_registry.hpp"
#include "sim_test_support.hpp"

namespace ncsmac::sim {
namespace {

using testing::expect_identical;
using testing::make_config;
using testing::scheduled_specs;
using testing::spec_of;

SimulationConfig ideal_config(const mac::ProtocolSpec& spec, std::size_t n, std::uint64_t seed) {
  return testing::three_class_config(spec, n, "ideal", seed, 2000);  // 20 s at N ≤ 15
}

// Every repetition replayed from one recording equals the event engine's, repetition 0 (the
// one recorded) included.
void expect_replays_match(const SimulationConfig& config, std::uint64_t repetitions) {
  ASSERT_EQ(batched_ideal_refusal(config), "");
  const RecordedRun recorded = record_ideal_schedule(config, 0);
  ASSERT_TRUE(recorded.schedule.has_value());
  expect_identical(recorded.result, simulate_events(config, 0));
  for (std::uint64_t repetition = 0; repetition < repetitions; ++repetition) {
    SCOPED_TRACE("repetition " + std::to_string(repetition));
    const std::optional<RunResult> replayed =
        run_ideal_schedule(*recorded.schedule, config, repetition);
    ASSERT_TRUE(replayed.has_value());
    expect_identical(*replayed, simulate_events(config, repetition));
  }
}

TEST(BatchedIdealEngine, EqualsTheEventEngineForEveryScheduledProtocolSizeAndSeed) {
  for (const mac::ProtocolSpec& spec : scheduled_specs()) {
    for (const std::size_t n : {1U, 2U, 3U, 15U, 100U}) {
      for (const std::uint64_t seed : {1U, 7U, 20261223U}) {
        SCOPED_TRACE(spec.name + " policy " + spec.policy.value_or("-") + " N = " +
                     std::to_string(n) + " seed " + std::to_string(seed));
        expect_replays_match(ideal_config(spec, n, seed), n <= 15 ? 3 : 2);
      }
    }
  }
}

// N scalar loops x' = a x + u + w (Σ = Q = R = 1) under round robin, ideal preset: between two
// updates, 15 steps apart at N = 15, the error grows about a^15.
SimulationConfig unstable_config(double a, std::size_t n, Step steps) {
  SimulationConfig config = make_config(n, spec_of("round_robin"));
  const Matrix one = Matrix::Identity(1, 1);
  const LtiSystem system(a * one, one, one, one, one);
  for (LoopSetup& loop : config.loops) loop = LoopSetup{"unstable", system, design_lqr(system), std::nullopt};
  attach_protocol(spec_of("round_robin"), config);
  config.step_count = steps;
  config.window = EvaluationWindow{steps / 6, steps * 5 / 6 - 1};
  return config;
}

TEST(BatchedIdealEngine, DivergingLoopsAreFlaggedAsTheEventEngineFlagsThem) {
  // a = 4: |x|² reaches about 4^30 ≈ 1e18 before each update, past the threshold, and stays
  // finite.
  const SimulationConfig config = unstable_config(4.0, 15, 600);
  bool any_diverged = false;
  const RecordedRun recorded = record_ideal_schedule(config, 0);
  ASSERT_TRUE(recorded.schedule.has_value());
  for (std::uint64_t repetition = 0; repetition < 4; ++repetition) {
    const RunResult events = simulate_events(config, repetition);
    any_diverged = any_diverged || events.diverged;
    const std::optional<RunResult> replayed = run_ideal_schedule(*recorded.schedule, config, repetition);
    ASSERT_TRUE(replayed.has_value());
    expect_identical(*replayed, events);
  }
  EXPECT_TRUE(any_diverged) << "the case no longer diverges: it tests nothing";
}

TEST(BatchedIdealEngine, AStateThatStopsBeingFiniteGoesBackToTheEventEngine) {
  // a = 1000 at N = 100: 1000^100 overflows.
  const SimulationConfig config = unstable_config(1000.0, 100, 600);
  const RunResult first = simulate_events(config, 0);
  ASSERT_LT(first.steps_simulated, config.step_count) << "the case must overflow to inf";
  // No schedule from a run that ended early; the replay of another config's schedule refuses
  // the overflowing one, and simulate() gives the event engine's result.
  EXPECT_FALSE(record_ideal_schedule(config, 0).schedule.has_value());
  SimulationConfig short_run = config;
  short_run.step_count = 50;
  const RecordedRun recorded = record_ideal_schedule(short_run, 0);
  ASSERT_TRUE(recorded.schedule.has_value());
  IdealSchedule stretched = *recorded.schedule;
  stretched.recorded.steps_simulated = config.step_count;
  EXPECT_FALSE(run_ideal_schedule(stretched, config, 0).has_value());
  // The run ends before the window is full: NaN or infinite means, compared by their bits.
  const auto bits = [](double value) { return std::bit_cast<std::uint64_t>(value); };
  for (std::uint64_t repetition = 0; repetition < 3; ++repetition) {
    const RunResult got = simulate(config, repetition);
    const RunResult want = simulate_events(config, repetition);
    EXPECT_EQ(got.steps_simulated, want.steps_simulated);
    EXPECT_LT(got.steps_simulated, config.step_count);
    EXPECT_EQ(got.diverged, want.diverged);
    EXPECT_EQ(got.divergence, want.divergence);
    EXPECT_EQ(got.transmissions, want.transmissions);
    EXPECT_EQ(got.deliveries, want.deliveries);
    EXPECT_EQ(bits(got.network.mean_aoi), bits(want.network.mean_aoi));
    EXPECT_EQ(bits(got.network.mean_estimation_error_sq), bits(want.network.mean_estimation_error_sq));
    EXPECT_EQ(bits(got.network.mean_lqg_cost), bits(want.network.mean_lqg_cost));
  }
}

TEST(BatchedIdealEngine, RefusesWhatItCannotReplay) {
  const SimulationConfig ideal = make_config(3, spec_of("round_robin"));
  EXPECT_EQ(batched_ideal_refusal(ideal), "");
  const auto refused = [](const SimulationConfig& config, const std::string& reason) {
    EXPECT_EQ(batched_ideal_refusal(config), reason);
    EXPECT_FALSE(simulate_batched_ideal(config, 0, kNeverStop).has_value());
    EXPECT_THROW(record_ideal_schedule(config, 0), std::invalid_argument);
  };
  refused(make_config(3, spec_of("round_robin"), "lab"), "the sampling phases are random");
  refused(make_config(3, spec_of("slotted_aloha")),
          "slotted_aloha is random access: its nodes act on their samples, by random draws");
  refused(make_config(3, spec_of("adra")), "adra is random access: its nodes act on their samples, by random draws");
  SimulationConfig config = ideal;
  config.medium.default_link.loss_probability = 0.1;
  refused(config, "the default link loses frames");
  config = ideal;
  config.medium.default_link.gilbert_elliott = medium::GilbertElliott{};
  refused(config, "the default link loses frames");
  config = ideal;
  config.loops[1].uplink = medium::LinkModel{};
  refused(config, "loop 2 has an uplink of its own");
  config = ideal;
  config.traced_loops = {1};
  refused(config, "a trace is asked for");
  config = ideal;
  config.loops[1].sample_period = 2 * config.sample_period;
  refused(config, "a loop samples at a period of its own");
  config = ideal;
  config.processing_jitter = kMicrosecond;
  refused(config, "the radios have a processing jitter");
  config = ideal;
  config.rx_power_spread_db = 3.0;
  refused(config, "the received powers are spread");
  refused(make_config(2, spec_of("round_robin"), "ideal", {"pendulum"}), "loop 1 is not scalar");
  config = ideal;
  attach_protocol(spec_of("mef"), config, [] { return mac::make_policy("mef"); });
  refused(config, "the scheduling policy is not a registered one");
  config = ideal;
  const NodeFactory nodes = config.make_node;
  config.make_node = [nodes](mac::LoopId loop, RandomStream random) { return nodes(loop, random); };
  refused(config, "the MAC machines are not one attach_protocol's");
  config = ideal;
  config.loops.push_back(config.loops[0]);
  refused(config, "the MAC machines were made for another network");
}

TEST(BatchedIdealEngine, SimulateReplaysTheScheduleItCachedAndTellsConfigsApart) {
  SimulationConfig config = ideal_config(spec_of("mef"), 15, 3);
  for (std::uint64_t repetition = 0; repetition < 4; ++repetition) {
    expect_identical(simulate(config, repetition), simulate_events(config, repetition));
  }
  // Copies share the cache: each change a schedule depends on records a schedule of its own.
  SimulationConfig longer = config;
  longer.step_count = 2400;
  SimulationConfig other_loops = config;
  std::swap(other_loops.loops[0], other_loops.loops[2]);
  SimulationConfig other_window = config;
  other_window.window = EvaluationWindow{10, 20};
  for (const SimulationConfig* changed : {&longer, &other_loops, &other_window}) {
    for (std::uint64_t repetition = 4; repetition < 6; ++repetition) {
      expect_identical(simulate(*changed, repetition), simulate_events(*changed, repetition));
    }
  }
  // The seed is no part of the schedule: another seed replays it with its own noise.
  SimulationConfig other_seed = config;
  other_seed.seed = 99;
  expect_identical(simulate(other_seed, 1), simulate_events(other_seed, 1));
}

TEST(BatchedIdealEngine, StopsWhenAskedAsTheEventEngineDoes) {
  const SimulationConfig config = ideal_config(spec_of("round_robin"), 3, 1);
  const RecordedRun recorded = record_ideal_schedule(config, 0);
  ASSERT_TRUE(recorded.schedule.has_value());
  const std::atomic<bool> stop{true};
  EXPECT_THROW(run_ideal_schedule(*recorded.schedule, config, 0, stop), SimulationStopped);
  EXPECT_THROW(simulate(config, 1, stop), SimulationStopped);
  EXPECT_THROW(simulate_events(config, 1, stop), SimulationStopped);
}

TEST(BatchedIdealEngine, RepetitionsOnSeveralThreadsEqualTheEventEngines) {
  const SimulationConfig config = ideal_config(spec_of("pmef"), 15, 5);
  constexpr std::uint64_t kRepetitions = 8;
  std::vector<RunResult> results(kRepetitions);
  std::vector<std::thread> threads;
  for (std::uint64_t thread = 0; thread < 2; ++thread) {
    threads.emplace_back([&, thread] {
      for (std::uint64_t r = thread; r < kRepetitions; r += 2) results[r] = simulate(config, r);
    });
  }
  for (std::thread& thread : threads) thread.join();
  for (std::uint64_t r = 0; r < kRepetitions; ++r) expect_identical(results[r], simulate_events(config, r));
}

}  // namespace
}  // namespace ncsmac::sim
