// Tests for src/sim/mac_pass_engine.cpp: for every configuration it accepts, its results equal
// the event engine's bit for bit (scheduled protocols and policies × N × the lab and GMSK
// presets × seeds × repetitions, lossy links, diverging loops); a state that overflows goes
// back to the event engine; it refuses by name what it cannot take; simulate() picks it.
#include "ncsmac/sim/mac_pass_engine.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "ncsmac/mac/policy_registry.hpp"
#include "ncsmac/sim/batched_ideal_engine.hpp"
#include "ncsmac/sim/simulator.hpp"
#include "sim_test_support.hpp"

namespace ncsmac::sim {
namespace {

using testing::expect_identical;
using testing::make_config;
using testing::scheduled_specs;
using testing::spec_of;

SimulationConfig config_of(const mac::ProtocolSpec& spec, std::size_t n, const std::string& preset,
                           std::uint64_t seed) {
  return testing::three_class_config(spec, n, preset, seed, 1500);
}

// The pass applies and equals the event engine. Returns false when the pass gave way to the
// event engine (a sample asked for something), which simulate() then runs.
bool expect_pass_matches(const SimulationConfig& config, std::uint64_t repetition) {
  EXPECT_EQ(mac_pass_refusal(config), "");
  const RunResult events = simulate_events(config, repetition);
  expect_identical(simulate(config, repetition), events);
  const std::optional<RunResult> passed = simulate_mac_pass(config, repetition, kNeverStop);
  if (!passed) return false;
  expect_identical(*passed, events);
  return true;
}

TEST(MacPassEngine, EqualsTheEventEngineForEveryScheduledProtocolSizePresetAndSeed) {
  int runs = 0, passed = 0;
  for (const mac::ProtocolSpec& spec : scheduled_specs()) {
    for (const std::size_t n : {1U, 2U, 3U, 15U, 40U}) {
      for (const char* preset : {"lab", "gmsk"}) {
        for (const std::uint64_t seed : {1U, 20261223U}) {
          for (const std::uint64_t repetition : {0U, 3U}) {
            SCOPED_TRACE(spec.name + " policy " + spec.policy.value_or("-") + " N = " +
                         std::to_string(n) + " " + preset + " seed " + std::to_string(seed) +
                         " repetition " + std::to_string(repetition));
            ++runs;
            const bool used = expect_pass_matches(config_of(spec, n, preset, seed), repetition);
            passed += used ? 1 : 0;
            // A polling node's sample never asks for anything (node_mac.hpp): always a pass.
            if (spec.name == "wifresh" || spec.name == "pmef") {
              EXPECT_TRUE(used);
            }
          }
        }
      }
    }
  }
  // The beacon schedule's samples ask for nothing once its nodes know their slots: nearly all.
  EXPECT_GT(passed, runs * 9 / 10) << passed << " of " << runs << " runs took the pass";
}

TEST(MacPassEngine, EqualsTheEventEngineOnLossyLinksWithUplinksOfTheirOwn) {
  for (const char* name : {"round_robin", "mef", "pmef"}) {
    SimulationConfig config = config_of(spec_of(name), 15, "lab", 5);
    config.medium.default_link.loss_probability = 0.2;
    config.loops[3].uplink = config.medium.default_link;
    config.loops[3].uplink->loss_probability = 0.6;
    config.medium.default_link.gilbert_elliott = medium::GilbertElliott{};
    for (const std::uint64_t repetition : {0U, 1U}) {
      SCOPED_TRACE(std::string(name) + " repetition " + std::to_string(repetition));
      EXPECT_TRUE(expect_pass_matches(config, repetition));
    }
  }
}

// Beyond one frame of loops a beacon goes at its end only to the loops its schedule names, and
// every other node takes it when it next acts (Simulation::defer_beacon, catch_up): the
// results stay the event engine's, on lossless and lossy downlinks, with Gilbert–Elliott
// links, with jitter (lab) and without (gmsk, ideal), and the pass stays the one that runs.
TEST(MacPassEngine, EqualsTheEventEngineWhenBeaconsReachOnlyTheLoopsTheyName) {
  int runs = 0, passed = 0;
  for (const mac::ProtocolSpec& spec : scheduled_specs()) {
    if (spec.name == "wifresh" || spec.name == "pmef") continue;  // polls, no beacons
    for (const std::size_t n : {45U, 130U}) {
      for (const char* preset : {"lab", "gmsk", "ideal"}) {
        for (const int link : {0, 1, 2}) {  // lossless, lossy, Gilbert–Elliott
          SimulationConfig config = config_of(spec, n, preset, 7 + n);
          if (link == 1) config.medium.default_link.loss_probability = 0.3;
          if (link == 2) config.medium.default_link.gilbert_elliott = medium::GilbertElliott{0.3, 0.1, 0.0, 1.0};
          for (const std::uint64_t repetition : {0U, 2U}) {
            SCOPED_TRACE(spec.name + " policy " + spec.policy.value_or("-") + " N = " +
                         std::to_string(n) + " " + preset + " link " + std::to_string(link) +
                         " repetition " + std::to_string(repetition));
            ++runs;
            passed += expect_pass_matches(config, repetition) ? 1 : 0;
          }
        }
      }
    }
  }
  EXPECT_GT(passed, runs * 9 / 10) << passed << " of " << runs << " runs took the pass";
}

// A poll and its answer go on the air without the event queue (Simulation's direct
// transmission) until the gateway is asked for another frame before its poll has started or
// ended: a poll timeout shorter than the processing delay (lab: 0.5 to 1.5 ms) or than the
// poll's airtime (gmsk: no delay, 0.9 ms for a poll) polls again while the first poll waits.
// That poll then goes through the queue, in its place, and the results stay the event
// engine's.
TEST(MacPassEngine, EqualsTheEventEngineWhenAPollTimesOutBeforeItIsOnTheAir) {
  for (const char* name : {"wifresh", "pmef"}) {
    for (const char* preset : {"lab", "gmsk"}) {
      for (const DurationNs timeout_us : {300, 700, 1100, 1700, 2600}) {
        mac::ProtocolSpec spec = spec_of(name);
        spec.poll_timeout = timeout_us * kMicrosecond;
        SimulationConfig config = config_of(spec, 15, preset, 11);
        config.medium.default_link.loss_probability = 0.1;
        SCOPED_TRACE(std::string(name) + " " + preset + " poll timeout " +
                     std::to_string(timeout_us) + " us");
        EXPECT_TRUE(expect_pass_matches(config, 1));
      }
    }
  }
}

// N scalar loops x' = a x + u + w (Σ = Q = R = 1), lab preset.
SimulationConfig unstable_config(const char* protocol, double a, std::size_t n, Step steps) {
  SimulationConfig config = make_config(n, spec_of(protocol), "lab");
  const Matrix one = Matrix::Identity(1, 1);
  const LtiSystem system(a * one, one, one, one, one);
  for (LoopSetup& loop : config.loops) loop = LoopSetup{"unstable", system, design_lqr(system), std::nullopt};
  attach_protocol(spec_of(protocol), config);
  config.step_count = steps;
  config.window = EvaluationWindow{steps / 6, steps * 5 / 6 - 1};
  return config;
}

TEST(MacPassEngine, DivergingLoopsAreFlaggedAsTheEventEngineFlagsThem) {
  // a = 4: |x|² reaches about 4^30 ≈ 1e18 between updates, past the threshold, and stays
  // finite; the first flagged is the first sampled, by phase, of the first step past it.
  for (const char* protocol : {"round_robin", "pmef"}) {
    const SimulationConfig config = unstable_config(protocol, 4.0, 15, 600);
    bool any_diverged = false;
    for (std::uint64_t repetition = 0; repetition < 4; ++repetition) {
      SCOPED_TRACE(std::string(protocol) + " repetition " + std::to_string(repetition));
      any_diverged = any_diverged || simulate_events(config, repetition).diverged;
      EXPECT_TRUE(expect_pass_matches(config, repetition));
    }
    EXPECT_TRUE(any_diverged) << "the case no longer diverges: it tests nothing";
  }
  // Every state past a threshold below 0: the first flagged is the loop sampled first.
  SimulationConfig every_state = config_of(spec_of("pmef"), 15, "lab", 3);
  every_state.divergence_threshold = -1.0;
  ASSERT_TRUE(simulate_events(every_state, 0).diverged);
  EXPECT_TRUE(expect_pass_matches(every_state, 0));
}

TEST(MacPassEngine, AStateThatStopsBeingFiniteGoesBackToTheEventEngine) {
  // a = 1000 at N = 100: 1000^100 overflows; the event engine ends the run there.
  const SimulationConfig config = unstable_config("pmef", 1000.0, 100, 600);
  const RunResult events = simulate_events(config, 0);
  ASSERT_LT(events.steps_simulated, config.step_count) << "the case must overflow to inf";
  EXPECT_FALSE(simulate_mac_pass(config, 0, kNeverStop).has_value());
  const RunResult got = simulate(config, 0);
  EXPECT_EQ(got.steps_simulated, events.steps_simulated);
  EXPECT_EQ(got.divergence, events.divergence);
  EXPECT_EQ(got.transmissions, events.transmissions);
  EXPECT_EQ(got.deliveries, events.deliveries);
}

TEST(MacPassEngine, RefusesWhatItCannotTake) {
  const SimulationConfig lab = make_config(3, spec_of("round_robin"), "lab");
  EXPECT_EQ(mac_pass_refusal(lab), "");
  // The ideal preset goes to the batched ideal engine first; the pass takes it too.
  EXPECT_EQ(mac_pass_refusal(make_config(3, spec_of("pmef"), "ideal")), "");
  const auto refused = [](const SimulationConfig& config, const std::string& reason) {
    EXPECT_EQ(mac_pass_refusal(config), reason);
    EXPECT_FALSE(simulate_mac_pass(config, 0, kNeverStop).has_value());
  };
  refused(make_config(3, spec_of("slotted_aloha"), "lab"),
          "slotted_aloha is random access: its nodes act on their samples, by random draws");
  refused(make_config(3, spec_of("aloha"), "lab"), "aloha is random access: its nodes act on their samples, by random draws");
  SimulationConfig config = lab;
  config.traced_loops = {1};
  refused(config, "a trace is asked for");
  config = lab;
  config.loops[1].sample_period = 2 * config.sample_period;
  refused(config, "a loop samples at a period of its own");
  config = lab;
  config.step_count = 4'000'001;
  refused(config, "4000001 steps: the MAC pass keeps its deliveries for at most 4000000 steps");
  refused(make_config(2, spec_of("round_robin"), "lab", {"pendulum"}), "loop 1 is not scalar");
  config = lab;
  attach_protocol(spec_of("mef"), config, [] { return mac::make_policy("mef"); });
  refused(config, "the scheduling policy is not a registered one");
  config = lab;
  const NodeFactory nodes = config.make_node;
  config.make_node = [nodes](mac::LoopId loop, RandomStream random) { return nodes(loop, random); };
  refused(config, "the MAC machines are not one attach_protocol's");
  config = lab;
  config.loops.push_back(config.loops[0]);
  refused(config, "the MAC machines were made for another network");
}

TEST(MacPassEngine, StopsWhenAsked) {
  const SimulationConfig config = config_of(spec_of("pmef"), 3, "lab", 1);
  const std::atomic<bool> stop{true};
  EXPECT_THROW(simulate_mac_pass(config, 0, stop), SimulationStopped);
  EXPECT_THROW(simulate(config, 0, stop), SimulationStopped);
}

}  // namespace
}  // namespace ncsmac::sim
