// Reading run scenarios: sections, presets, --set overrides, and errors naming file and key.
#include "ncsmac/scenario/run_scenario.hpp"

#include <cmath>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "ncsmac/sim/attach_protocol.hpp"
#include "ncsmac/sim/simulator.hpp"
#include "scenario/scenario_test_support.hpp"

namespace ncsmac {
namespace {

using ::testing::HasSubstr;

constexpr const char* kMinimal = R"(
[loop_class.easy]
builtin = "easy"
[loop_class.hard]
builtin = "hard"
[network]
classes = ["easy", "hard"]
loops = 5
[protocol]
name = "round_robin"
)";

ConfigError run_error(const std::string& text, const std::vector<std::string>& overrides = {}) {
  const std::string file = testing::write_temp_toml(text);
  try {
    (void)load_run_scenario(file, overrides);
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "loaded without error";
  return ConfigError("", "", "");
}

TEST(RunScenario, ClassesRepeatInOrderAndDefaultsAreThePapers) {
  const RunScenario s = load_run_scenario(testing::write_temp_toml(kMinimal));
  EXPECT_EQ(s.loop_classes, (std::vector<std::string>{"easy", "hard", "easy", "hard", "easy"}));
  ASSERT_EQ(s.simulation.loops.size(), 5u);
  EXPECT_EQ(s.simulation.loops[1].system.A()(0, 0), 1.2);
  EXPECT_EQ(s.protocol.name, "round_robin");
  EXPECT_EQ(s.protocol.frame_length_slots, 20);
  EXPECT_EQ(s.protocol.slot_duration, 10 * kMillisecond);
  EXPECT_EQ(s.simulation.step_count, 3000);  // 30 s at 100 Hz
  EXPECT_EQ(s.simulation.window.first, 501);
  EXPECT_EQ(s.simulation.window.last, 2500);
  EXPECT_EQ(s.repetitions, 20u);
  // The lab preset by default.
  EXPECT_EQ(s.simulation.data_airtime, 3 * kMillisecond);
  EXPECT_TRUE(s.simulation.medium.capture_enabled);
  EXPECT_EQ(s.simulation.phases, sim::PhaseMode::random);
}

TEST(RunScenario, IdealPresetFillsTheSlotAndAlignsPhases) {
  const RunScenario s = load_run_scenario(testing::write_temp_toml(
      std::string(kMinimal) + "[medium]\npreset = \"ideal\"\n"));
  EXPECT_EQ(s.simulation.control_airtime, 1 * kMicrosecond);
  EXPECT_EQ(*s.simulation.data_airtime + *s.simulation.control_airtime, 10 * kMillisecond);
  EXPECT_FALSE(s.simulation.medium.capture_enabled);
  EXPECT_EQ(s.simulation.medium.default_link.loss_probability, 0.0);
  EXPECT_EQ(s.simulation.processing_jitter, 0);
  EXPECT_EQ(s.simulation.phases, sim::PhaseMode::aligned);
}

TEST(RunScenario, GmskPresetAndItsCaptureWindowKey) {
  const RunScenario s = load_run_scenario(testing::write_temp_toml(
      std::string(kMinimal) + "[medium]\npreset = \"gmsk\"\n"));
  EXPECT_EQ(s.simulation.medium.capture_window_ns, 128 * kMicrosecond);
  EXPECT_EQ(s.simulation.medium.capture_threshold_db, 10.0);
  const RunScenario set = load_run_scenario(testing::write_temp_toml(
      std::string(kMinimal) + "[medium]\npreset = \"gmsk\"\ncapture_window_us = 40\n"));
  EXPECT_EQ(set.simulation.medium.capture_window_ns, 40 * kMicrosecond);
  EXPECT_THAT(run_error(std::string(kMinimal) + "[medium]\ncapture_window_us = -1\n").what(),
              HasSubstr("capture_window_us"));
}

TEST(RunScenario, SetOverridesValuesAndAddsSections) {
  const RunScenario s = load_run_scenario(
      testing::write_temp_toml(kMinimal),
      {"protocol.name=pmef", "protocol.metric=mse", "network.loops=7", "run.repetitions=3",
       "medium.loss_probability=0.5", "timing.phases=aligned"});
  EXPECT_EQ(s.protocol.name, "pmef");
  EXPECT_EQ(s.protocol.metric, mac::RankingMetric::mse);
  EXPECT_EQ(s.loop_classes.size(), 7u);
  EXPECT_EQ(s.repetitions, 3u);
  EXPECT_EQ(s.simulation.medium.default_link.loss_probability, 0.5);
  EXPECT_EQ(s.simulation.phases, sim::PhaseMode::aligned);
  const RunScenario by_cost =
      load_run_scenario(testing::write_temp_toml(kMinimal), {"protocol.metric=control_cost"});
  EXPECT_EQ(by_cost.protocol.metric, mac::RankingMetric::control_cost);
}

TEST(RunScenario, ErrorsNameTheKey) {
  EXPECT_EQ(run_error(kMinimal, {"protocol.name=token_ring"}).key(), "protocol.name");
  EXPECT_THAT(run_error(kMinimal, {"protocol.name=token_ring"}).problem(), HasSubstr("pmef"));
  EXPECT_EQ(run_error(kMinimal, {"protocol.metric=cost"}).key(), "protocol.metric");
  EXPECT_THAT(run_error(kMinimal, {"protocol.metric=cost"}).problem(), HasSubstr("control_cost"));
  EXPECT_EQ(run_error(kMinimal, {"protocol.nmae=pmef"}).key(), "protocol.nmae");
  EXPECT_EQ(run_error(kMinimal, {"network.classes=[\"medium\"]"}).key(), "network.classes");
  EXPECT_EQ(run_error(kMinimal, {"medium.preset=space"}).key(), "medium.preset");
  EXPECT_EQ(run_error(kMinimal, {"medium.loss_probability=1.5"}).key(), "medium.loss_probability");
  EXPECT_EQ(run_error(kMinimal, {"run.evaluation_last_step=5000"}).key(), "run.evaluation_last_step");
  EXPECT_EQ(run_error(kMinimal, {"run.trace_loops=[9]"}).key(), "run.trace_loops");
  EXPECT_EQ(run_error(kMinimal, {"protocol.access_probability=0"}).key(), "protocol.access_probability");
  EXPECT_EQ(run_error(kMinimal, {"timing.phases=sometimes"}).key(), "timing.phases");
  EXPECT_EQ(run_error(kMinimal, {"noequals"}).file(), "--set");
}

TEST(RunScenario, DivergenceThresholdDefaultsToTheOneDefinitionAndIsChecked) {
  EXPECT_EQ(load_run_scenario(testing::write_temp_toml(kMinimal)).simulation.divergence_threshold,
            sim::kDefaultDivergenceThreshold);
  EXPECT_EQ(load_run_scenario(testing::write_temp_toml(kMinimal), {"run.divergence_threshold=1e6"})
                .simulation.divergence_threshold,
            1e6);
  EXPECT_TRUE(std::isinf(load_run_scenario(testing::write_temp_toml(kMinimal), {"run.divergence_threshold=inf"})
                             .simulation.divergence_threshold));
  for (const char* bad : {"0", "-1", "nan", "\"big\""}) {
    SCOPED_TRACE(bad);
    const ConfigError e = run_error(kMinimal, {std::string("run.divergence_threshold=") + bad});
    EXPECT_EQ(e.key(), "run.divergence_threshold");
  }
  EXPECT_THAT(run_error(kMinimal, {"run.divergence_threshold=0"}).problem(), HasSubstr("must be a number > 0"));
}

// 1e12 s at 100 Hz are 1e14 steps: rejected on its key with the limit and why, before any
// step count overflows; the limit counts loops × steps, so fewer loops allow longer runs.
TEST(RunScenario, ARepetitionThatCannotFinishIsRejectedWithTheLimit) {
  const ConfigError e = run_error(kMinimal, {"run.duration_s=1e12"});
  EXPECT_EQ(e.key(), "run.duration_s");
  EXPECT_THAT(e.problem(), HasSubstr("1e+14 steps of 10 ms for 5 loops"));
  EXPECT_THAT(e.problem(), HasSubstr("at most 1e+11"));
  EXPECT_THAT(e.problem(), HasSubstr("one core"));
  // 5 loops × 2e10 steps = 1e11: the limit itself is allowed, one step per loop more is not.
  EXPECT_EQ(load_run_scenario(testing::write_temp_toml(kMinimal), {"run.duration_s=2e8"}).simulation.step_count,
            20'000'000'000);
  EXPECT_EQ(run_error(kMinimal, {"run.duration_s=200000000.01"}).key(), "run.duration_s");
  // Without [run], a tiny sample period passes the limit with the default 30 s.
  EXPECT_EQ(run_error(kMinimal, {"timing.sample_period_ms=1e-6"}).key(), "run.duration_s");
}

TEST(RunScenario, ATraceThatCannotFitInMemoryIsRejectedWithTheLimit) {
  // 2 loops × 2.5e6 steps = 5e6 rows > 4e6; one loop (2.5e6 rows) is fine.
  const ConfigError e = run_error(kMinimal, {"run.duration_s=25000", "run.trace_loops=[1, 2]"});
  EXPECT_EQ(e.key(), "run.trace_loops");
  EXPECT_THAT(e.problem(), HasSubstr("5e+06 trace rows per repetition; at most 4e+06"));
  EXPECT_NO_THROW(load_run_scenario(testing::write_temp_toml(kMinimal), {"run.duration_s=25000", "run.trace_loops=[1]"}));
}

TEST(RunScenario, NetworkAndProtocolAreRequired) {
  EXPECT_EQ(run_error("[loop_class.easy]\nbuiltin = \"easy\"\n").key(), "network");
  EXPECT_EQ(run_error("[loop_class.easy]\nbuiltin = \"easy\"\n[network]\nloops = 2\n").key(),
            "protocol");
}

TEST(RunScenario, InspectAcceptsARunScenario) {
  EXPECT_EQ(load_scenario_file(testing::write_temp_toml(kMinimal)).loop_classes.size(), 2u);
}

}  // namespace
}  // namespace ncsmac

namespace ncsmac {
namespace {

constexpr const char* kWithLoopOverrides = R"(
[loop_class.easy]
builtin = "easy"
[loop_class.hard]
builtin = "hard"
[network]
classes = ["easy"]
loops = 4
[network.loop.2]
class = "hard"
[network.loop.3]
loss_probability = 1.0
[network.loop.4]
rx_power_dbm = -80
[protocol]
name = "round_robin"
[medium]
preset = "lab"
[run]
duration_s = 3
evaluation_first_step = 51
evaluation_last_step = 250
)";

TEST(RunScenarioLoopOverrides, ClassAndUplinkOfSingleLoops) {
  const RunScenario s = load_run_scenario(testing::write_temp_toml(kWithLoopOverrides));
  EXPECT_EQ(s.loop_classes, (std::vector<std::string>{"easy", "hard", "easy", "easy"}));
  EXPECT_EQ(s.simulation.loops[1].class_name, "hard");
  EXPECT_FALSE(s.simulation.loops[0].uplink.has_value());
  ASSERT_TRUE(s.simulation.loops[2].uplink.has_value());
  EXPECT_EQ(s.simulation.loops[2].uplink->loss_probability, 1.0);
  EXPECT_EQ(s.simulation.loops[2].uplink->rx_power_dbm, s.simulation.medium.default_link.rx_power_dbm);
  ASSERT_TRUE(s.simulation.loops[3].uplink.has_value());
  EXPECT_EQ(s.simulation.loops[3].uplink->rx_power_dbm, -80.0);
}

TEST(RunScenarioLoopOverrides, ALoopWhoseUplinkLosesEverythingIsNeverHeard) {
  RunScenario s = load_run_scenario(testing::write_temp_toml(kWithLoopOverrides));
  sim::attach_protocol(s.protocol, s.simulation);
  const sim::RunResult r = sim::simulate(s.simulation, 0);
  EXPECT_GT(r.loops[2].transmissions, 60u);  // RR: one slot in 4 of 300
  EXPECT_EQ(r.loops[2].deliveries, 0u);
  EXPECT_EQ(r.loops[2].link_losses, r.loops[2].transmissions);
  EXPECT_GT(r.loops[0].deliveries, 60u);
}

TEST(RunScenarioLoopOverrides, ErrorsNameTheLoopAndKey) {
  const std::string base = R"(
[loop_class.easy]
builtin = "easy"
[network]
classes = ["easy"]
loops = 4
[protocol]
name = "round_robin"
)";
  EXPECT_THAT(run_error(base + "[network.loop.5]\nclass = \"easy\"\n").what(),
              HasSubstr("network.loop.5: must be a loop number 1..4"));
  EXPECT_THAT(run_error(base + "[network.loop.x]\nclass = \"easy\"\n").what(),
              HasSubstr("network.loop.x: must be a loop number 1..4"));
  EXPECT_THAT(run_error(base + "[network.loop.2]\nclass = \"mid\"\n").what(),
              HasSubstr("network.loop.2.class: \"mid\" is not a loop class of this file; defined: easy"));
  EXPECT_THAT(run_error(base + "[network.loop.2]\nphase = 3\n").what(),
              HasSubstr("network.loop.2.phase: unknown key; allowed here: class, rx_power_dbm, loss_probability, gilbert_elliott"));
  EXPECT_THAT(run_error(base + "[network.loop.2]\nloss_probability = 2\n").what(),
              HasSubstr("network.loop.2.loss_probability: must be a probability in [0, 1]"));
}

// [network] links cycles link classes over the loops as classes cycles loop classes; a loop's
// own keys go over its class's.
constexpr const char* kWithLinkClasses = R"(
[loop_class.easy]
builtin = "easy"
[network]
classes = ["easy"]
loops = 5
links = ["lossy", "clean", "bursty"]
[network.link.lossy]
loss_probability = 0.2
[network.link.clean]
[network.link.bursty]
gilbert_elliott = { mean_good_s = 2.0, mean_bad_s = 0.5, loss_good = 0.01, loss_bad = 0.9 }
[network.loop.4]
rx_power_dbm = -70
[network.loop.5]
loss_probability = 0.5
[protocol]
name = "pmef"
[medium]
preset = "lab"
loss_probability = 0.05
)";

TEST(RunScenarioLinkClasses, CycleOverTheLoopsUnderEachLoopsOwnKeys) {
  const RunScenario s = load_run_scenario(testing::write_temp_toml(kWithLinkClasses));
  const auto& loops = s.simulation.loops;
  ASSERT_EQ(loops.size(), 5u);
  ASSERT_TRUE(loops[0].uplink.has_value());
  EXPECT_EQ(loops[0].uplink->loss_probability, 0.2);
  EXPECT_FALSE(loops[0].uplink->gilbert_elliott.has_value());
  EXPECT_FALSE(loops[1].uplink.has_value());  // "clean" sets nothing: the medium's 0.05
  ASSERT_TRUE(loops[2].uplink.has_value());
  ASSERT_TRUE(loops[2].uplink->gilbert_elliott.has_value());
  EXPECT_EQ(loops[2].uplink->gilbert_elliott->mean_good_s, 2.0);
  EXPECT_EQ(loops[2].uplink->gilbert_elliott->loss_bad, 0.9);
  ASSERT_TRUE(loops[3].uplink.has_value());  // "lossy" with its own power
  EXPECT_EQ(loops[3].uplink->loss_probability, 0.2);
  EXPECT_EQ(loops[3].uplink->rx_power_dbm, -70.0);
  ASSERT_TRUE(loops[4].uplink.has_value());  // "clean" with its own loss
  EXPECT_EQ(loops[4].uplink->loss_probability, 0.5);
}

TEST(RunScenarioLinkClasses, ErrorsNameTheKeyAndWhatIsAllowed) {
  const std::string base = R"(
[loop_class.easy]
builtin = "easy"
[protocol]
name = "pmef"
[network]
classes = ["easy"]
loops = 4
)";
  EXPECT_THAT(run_error(base + "links = [\"lossy\"]\n").what(),
              HasSubstr("network.links: \"lossy\" is not a link class of this file "
                        "([network.link.NAME]); defined: none"));
  EXPECT_THAT(run_error(base + "links = [\"x\"]\n[network.link.lossy]\nloss_probability = 0.2\n")
                  .what(),
              HasSubstr("network.links: \"x\" is not a link class of this file "
                        "([network.link.NAME]); defined: lossy"));
  EXPECT_THAT(run_error(base + "links = []\n").what(),
              HasSubstr("network.links: must name at least one link class"));
  EXPECT_THAT(run_error(base + "[network.link.lossy]\nloss_probability = 0.2\n").what(),
              HasSubstr("network.link: link classes (lossy) are defined but network.links names "
                        "none of them"));
  EXPECT_THAT(run_error(base + "links = [\"a\"]\n[network.link.a]\nloss = 0.2\n").what(),
              HasSubstr("network.link.a.loss: unknown key; allowed here: rx_power_dbm, "
                        "loss_probability, gilbert_elliott"));
  EXPECT_THAT(run_error(base + "links = [\"a\"]\n[network.link.a]\nloss_probability = 1.5\n")
                  .what(),
              HasSubstr("network.link.a.loss_probability: must be a probability in [0, 1]"));
  EXPECT_THAT(
      run_error(base + "links = [\"a\"]\n[network.link.a]\ngilbert_elliott = { loss_bad = 2 }\n")
          .what(),
      HasSubstr("network.link.a.gilbert_elliott.loss_bad: must be a probability in [0, 1]"));
  EXPECT_THAT(run_error(base + "[network.loop.2]\ngilbert_elliott = { mean_bad_s = 0 }\n").what(),
              HasSubstr("network.loop.2.gilbert_elliott.mean_bad_s: must be > 0 (seconds)"));
}

// Per-loop sampling periods: [network] sample_periods_ms cycled over the loops, then
// [network.loop.K] sample_period_ms; a class given in continuous time is held at each loop's
// own period, a discrete one only runs at the network's.
constexpr const char* kPeriods = R"(
[loop_class.fast]
continuous = { A = 5.0, B = 1.0 }
sample_period_s = 0.01
sigma = 1
Q = 100
R = 1
[loop_class.easy]
builtin = "easy"
[network]
classes = ["fast"]
loops = 4
sample_periods_ms = [10, 20]
[network.loop.3]
sample_period_ms = 30
[protocol]
name = "pmef"
)";

TEST(RunScenarioPeriods, CycleOverTheLoopsAndHoldEachAtItsOwnPeriod) {
  const RunScenario s = load_run_scenario(testing::write_temp_toml(kPeriods));
  const auto& loops = s.simulation.loops;
  ASSERT_EQ(loops.size(), 4u);
  EXPECT_EQ(loops[0].sample_period, std::nullopt);  // the network's 10 ms
  EXPECT_EQ(loops[1].sample_period, 20 * kMillisecond);
  EXPECT_EQ(loops[2].sample_period, 30 * kMillisecond);
  EXPECT_EQ(loops[3].sample_period, 20 * kMillisecond);
  // Zero-order hold of dx/dt = 5x + u: A = e^{5T}, B = (e^{5T} − 1)/5.
  for (const auto& [index, period_s] : std::vector<std::pair<std::size_t, double>>{
           {0, 0.01}, {1, 0.02}, {2, 0.03}, {3, 0.02}}) {
    SCOPED_TRACE(index);
    EXPECT_NEAR(loops[index].system.A()(0, 0), std::exp(5 * period_s), 1e-12);
    EXPECT_NEAR(loops[index].system.B()(0, 0), (std::exp(5 * period_s) - 1) / 5, 1e-12);
    EXPECT_EQ(loops[index].system.sigma()(0, 0), 1.0);  // Σ, Q, R per sample, as the class says
    EXPECT_EQ(loops[index].system.Q()(0, 0), 100.0);
  }
  // The class's own model at its own period, unchanged.
  EXPECT_EQ(loops[0].system.A(), s.file.loop_classes[0].system.A());
  // The LQR design follows the model: its own gain, stabilising at its period.
  EXPECT_NE(loops[2].design.L(0, 0), loops[1].design.L(0, 0));
  for (const sim::LoopSetup& loop : loops) EXPECT_LT(loop.design.closed_loop_spectral_radius, 1.0);
}

TEST(RunScenarioPeriods, ErrorsNameTheKeyAndWhatIsAllowed) {
  const ConfigError shorter = run_error(kPeriods, {"network.loop.3.sample_period_ms=5"});
  EXPECT_EQ(shorter.key(), "network.loop.3.sample_period_ms");
  EXPECT_THAT(shorter.problem(), HasSubstr("shorter than timing.sample_period_ms (10 ms)"));
  EXPECT_THAT(shorter.problem(), HasSubstr("allowed 10 ms and up"));

  const ConfigError discrete = run_error(kPeriods, {"network.classes=[\"easy\"]"});
  EXPECT_EQ(discrete.key(), "network.sample_periods_ms");
  EXPECT_THAT(discrete.problem(), HasSubstr("loop 2: class \"easy\" is a discrete model"));
  EXPECT_THAT(discrete.problem(), HasSubstr("continuous = {A, B}"));
  // A discrete class at the network's period is fine.
  EXPECT_NO_THROW(load_run_scenario(testing::write_temp_toml(kPeriods),
                                    {"network.classes=[\"easy\"]", "network.sample_periods_ms=[10]",
                                     "network.loop.3.sample_period_ms=10"}));

  const ConfigError window = run_error(
      kPeriods, {"run.evaluation_first_step=501", "run.evaluation_last_step=501"});
  EXPECT_EQ(window.key(), "network.sample_periods_ms");
  EXPECT_THAT(window.problem(), HasSubstr("no sampling instant in the evaluation window"));

  for (const char* bad : {"[0]", "[-10]", "[]", "[\"fast\"]", "20"}) {
    SCOPED_TRACE(bad);
    EXPECT_EQ(run_error(kPeriods, {std::string("network.sample_periods_ms=") + bad}).key(),
              "network.sample_periods_ms");
  }
  EXPECT_EQ(run_error(kPeriods, {"network.loop.3.sample_period_ms=0"}).key(),
            "network.loop.3.sample_period_ms");
  EXPECT_EQ(run_error(kPeriods, {"network.loop.3.sample_period_ms=\"slow\""}).key(),
            "network.loop.3.sample_period_ms");
}

// The periods reach the simulator and the gateway: a run of the scenario simulates, each loop
// on its own grid.
TEST(RunScenarioPeriods, RunsInTheSimulator) {
  RunScenario s = load_run_scenario(testing::write_temp_toml(kPeriods),
                                    {"run.duration_s=2", "run.evaluation_first_step=50",
                                     "run.evaluation_last_step=150"});
  sim::attach_protocol(s.protocol, s.simulation);
  const sim::RunResult result = sim::simulate(s.simulation, 0);
  EXPECT_GT(result.deliveries, 0u);
  EXPECT_EQ(result.steps_simulated, 200);  // the 10 ms loop's
  for (const sim::LoopResult& loop : result.loops) EXPECT_GE(loop.mean_aoi, 1.0);
}

}  // namespace
}  // namespace ncsmac
