// Sweeps: the Cartesian product in file order, ranges, --set pinning or replacing an axis,
// and errors that name the file and the key.
#include "ncsmac/scenario/sweep.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "ncsmac/core/config_error.hpp"
#include "ncsmac/scenario/run_scenario.hpp"
#include "scenario/scenario_test_support.hpp"

namespace ncsmac {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

constexpr const char* kBase = R"(
[loop_class.easy]
builtin = "easy"
[network]
classes = ["easy"]
loops = 3
[protocol]
name = "round_robin"
)";

std::vector<std::string> labels(const Sweep& sweep) {
  std::vector<std::string> result;
  for (const SweepPoint& p : sweep.points) result.push_back(p.label);
  return result;
}

ConfigError sweep_error(const std::string& sweep_text, const std::vector<std::string>& overrides = {}) {
  try {
    (void)load_sweep(testing::write_temp_toml(std::string(kBase) + sweep_text), overrides);
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no error";
  return ConfigError("", "", "");
}

TEST(Sweep, WithoutASweepThereIsOnePointWithoutAssignments) {
  const Sweep sweep = load_sweep(testing::write_temp_toml(kBase));
  ASSERT_EQ(sweep.points.size(), 1u);
  EXPECT_EQ(sweep.points[0].label, "");
  EXPECT_TRUE(sweep.points[0].assignments().empty());
}

TEST(Sweep, PointsAreTheProductInFileOrderLastAxisFastest) {
  // "protocol" sorts after "network"; file order must win over key order.
  const Sweep sweep = load_sweep(testing::write_temp_toml(std::string(kBase) + R"(
[sweep]
protocol.name = ["round_robin", "pmef"]
network.loops = { first = 2, last = 4 }
)"));
  EXPECT_THAT(labels(sweep),
              ElementsAre("protocol.name=round_robin network.loops=2", "protocol.name=round_robin network.loops=3",
                          "protocol.name=round_robin network.loops=4", "protocol.name=pmef network.loops=2",
                          "protocol.name=pmef network.loops=3", "protocol.name=pmef network.loops=4"));
  EXPECT_THAT(sweep.points[4].assignments(), ElementsAre("protocol.name=\"pmef\"", "network.loops=3"));
  EXPECT_EQ(sweep.points[4].parameters[0].value_label, "pmef");  // unquoted
  for (std::size_t i = 0; i < sweep.points.size(); ++i) EXPECT_EQ(sweep.points[i].index, i);
}

TEST(Sweep, RangesTakeAStepAndArrayValuedKeysTakeArraysOfArrays) {
  const Sweep sweep = load_sweep(testing::write_temp_toml(std::string(kBase) + R"(
[sweep]
network.loops = { first = 2, last = 9, step = 3 }
network.classes = [["easy"], ["easy", "easy"]]
)"));
  ASSERT_EQ(sweep.points.size(), 6u);
  EXPECT_EQ(sweep.points[0].parameters[0].value_text, "2");
  EXPECT_EQ(sweep.points[5].parameters[0].value_text, "8");
  EXPECT_EQ(sweep.points[5].parameters[0].value_label, "8");
  // The array value goes back as TOML text that --set parses to the same array.
  const std::string file = testing::write_temp_toml(std::string(kBase) + "[sweep]\nnetwork.classes = [[\"easy\", \"easy\"]]\n");
  const Sweep one = load_sweep(file);
  const RunScenario scenario = load_run_scenario(file, one.points[0].assignments());
  EXPECT_EQ(scenario.loop_classes.size(), 3u);
}

TEST(Sweep, SettingASweptKeyPinsItAndSettingTheAxisReplacesIt) {
  const std::string file = testing::write_temp_toml(std::string(kBase) + R"(
[sweep]
protocol.name = ["round_robin", "pmef"]
network.loops = [2, 3]
)");
  EXPECT_THAT(labels(load_sweep(file, {"network.loops=7"})),
              ElementsAre("protocol.name=round_robin", "protocol.name=pmef"));
  EXPECT_THAT(labels(load_sweep(file, {"sweep.network.loops=[5]"})),
              ElementsAre("protocol.name=round_robin network.loops=5", "protocol.name=pmef network.loops=5"));
  // An axis added on the command line comes after the file's.
  EXPECT_EQ(load_sweep(file, {"sweep.run.seed=[1, 2]"}).points.size(), 8u);
  EXPECT_EQ(load_sweep(file, {"sweep.run.seed=[1, 2]"}).points[1].label,
            "protocol.name=round_robin network.loops=2 run.seed=2");
}

TEST(Sweep, EveryPointLoadsAsARunScenarioWithItsValues) {
  const std::string file = testing::write_temp_toml(std::string(kBase) + R"(
[sweep]
network.loops = [2, 6]
)");
  const Sweep sweep = load_sweep(file);
  EXPECT_EQ(load_run_scenario(file, sweep.points[0].assignments()).simulation.loops.size(), 2u);
  EXPECT_EQ(load_run_scenario(file, sweep.points[1].assignments()).simulation.loops.size(), 6u);
}

TEST(Sweep, BadAxesNameTheFileAndKey) {
  EXPECT_THAT(sweep_error("[sweep]\nnetwork.loops = []\n").what(), HasSubstr("sweep.network.loops: an empty sweep axis"));
  EXPECT_THAT(sweep_error("[sweep]\nnetwork.loops = 4\n").what(), HasSubstr("sweep.network.loops: a sweep axis is an array"));
  EXPECT_THAT(sweep_error("[sweep]\nnetwork.loops = { first = 5, last = 2 }\n").what(),
              HasSubstr("sweep.network.loops.last: must be >= first"));
  EXPECT_THAT(sweep_error("[sweep]\nnetwork.loops = { first = 2, last = 5, stride = 2 }\n").what(),
              HasSubstr("sweep.network.loops.stride: unknown key in a range; allowed: first, last, step"));
  EXPECT_THAT(sweep_error("[sweep]\nnetwork.loops = { first = 2 }\n").what(), HasSubstr("needs both first and last"));
  const std::string top_level = testing::write_temp_toml(std::string("sweep = 3\n") + kBase);
  EXPECT_THAT([&] { (void)load_sweep(top_level); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr(".toml: sweep: must be a table")));
  EXPECT_THAT(sweep_error("[sweep]\nrun.seed = { first = 0, last = 200000 }\n").what(), HasSubstr("more than"));
}

}  // namespace
}  // namespace ncsmac
