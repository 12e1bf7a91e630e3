// Loading loop classes from scenario files: every form, and errors that name file and key.
#include "ncsmac/scenario/scenario_file.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "fixture_support.hpp"
#include "ncsmac/control/inverted_pendulum.hpp"
#include "ncsmac/control/zero_order_hold.hpp"
#include "scenario/scenario_test_support.hpp"

namespace ncsmac {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

// The ConfigError a scenario text produces; fails the test when it loads.
ConfigError load_error(const std::string& text) {
  const std::string file = testing::write_temp_toml(text);
  try {
    (void)load_scenario_file(file);
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), file);
    return e;
  }
  ADD_FAILURE() << "scenario loaded without error:\n" << text;
  return ConfigError("", "", "");
}

TEST(ScenarioFile, PaperLoopsFileHasTheFiveClassesInFileOrder) {
  const ScenarioFile s =
      load_scenario_file(std::string(NCSMAC_SOURCE_DIR) + "/experiments/paper/loops.toml");
  ASSERT_EQ(s.loop_classes.size(), 5u);
  const std::vector<std::string> expected = {"easy", "mid", "hard", "pendulum",
                                             "pendulum_physical"};
  for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_EQ(s.loop_classes[i].name, expected[i]);
  EXPECT_EQ(s.loop_classes[1].system.A()(0, 0), 1.1);
  EXPECT_EQ(s.loop_classes[3].system.A(), paper_pendulum_A());
  EXPECT_EQ(s.name, "paper-loops");
}

// Every file in experiments/ loads for inspection, its run sections and [sweep] left unread
// (`ncsmac inspect` on a swept scenario once failed on "sweep: unknown key").
TEST(ScenarioFile, EveryExperimentFileLoadsWithItsSweep) {
  for (const char* name : {"contention_free", "random_access", "adra_threshold", "pendulum"}) {
    const ScenarioFile s = load_scenario_file(std::string(NCSMAC_SOURCE_DIR) +
                                              "/experiments/paper/" + name + ".toml");
    EXPECT_FALSE(s.loop_classes.empty()) << name;
  }
}

TEST(ScenarioFile, PhysicalPendulumIsTheExactZeroOrderHold) {
  const ScenarioFile s =
      load_scenario_file(std::string(NCSMAC_SOURCE_DIR) + "/experiments/paper/loops.toml");
  const ContinuousModel c = inverted_pendulum_continuous(PendulumParameters{});
  const DiscreteModel d = zero_order_hold(c.A, c.B, 0.01);
  EXPECT_LT(testing::relative_difference(s.loop_classes[4].system.A(), d.A), 1e-15);
  EXPECT_LT(testing::relative_difference(s.loop_classes[4].system.B(), d.B), 1e-15);
}

TEST(ScenarioFile, ExplicitMatricesAndBuiltinOverrides) {
  const std::string file = testing::write_temp_toml(R"(
[loop_class.custom]
A = [[1.0, 0.1], [0.0, 1.0]]
B = [[0.0], [0.1]]
sigma = { diag = [0.01, 0.02] }
Q = [[1, 0], [0, 1]]
R = 0.5

[loop_class.quiet_hard]
builtin = "hard"
sigma = 0.25
)");
  const ScenarioFile s = load_scenario_file(file);
  ASSERT_EQ(s.loop_classes.size(), 2u);
  EXPECT_EQ(s.loop_classes[0].system.sigma()(1, 1), 0.02);
  EXPECT_EQ(s.loop_classes[0].system.R()(0, 0), 0.5);
  EXPECT_EQ(s.loop_classes[1].system.A()(0, 0), 1.2);
  EXPECT_EQ(s.loop_classes[1].system.sigma()(0, 0), 0.25);
  EXPECT_EQ(s.loop_classes[1].system.Q()(0, 0), 100.0);
}

TEST(ScenarioFile, ContinuousModelIsDiscretised) {
  const std::string file = testing::write_temp_toml(R"(
[loop_class.decay]
continuous = { A = -2.0, B = 3.0 }
sample_period_s = 0.05
sigma = 1
Q = 1
R = 1
)");
  const ScenarioFile s = load_scenario_file(file);
  // Scalar closed form: A_d = e^{aT}, B_d = (e^{aT} − 1) b / a.
  EXPECT_NEAR(s.loop_classes[0].system.A()(0, 0), std::exp(-0.1), 1e-15);
  EXPECT_NEAR(s.loop_classes[0].system.B()(0, 0), (std::exp(-0.1) - 1.0) * 3.0 / -2.0, 1e-15);
}

TEST(ScenarioFile, UnknownTopLevelKey) {
  const ConfigError e = load_error("[loop_class.easy]\nbuiltin = \"easy\"\n[protocl]\n");
  EXPECT_EQ(e.key(), "protocl");
  EXPECT_THAT(e.problem(), AllOf(HasSubstr("unknown key"), HasSubstr("loop_class")));
}

TEST(ScenarioFile, UnknownLoopClassKey) {
  const ConfigError e = load_error("[loop_class.easy]\nbuiltin = \"easy\"\nsgima = 1\n");
  EXPECT_EQ(e.key(), "loop_class.easy.sgima");
  EXPECT_THAT(e.problem(), HasSubstr("sigma"));
}

TEST(ScenarioFile, UnknownBuiltinListsTheCatalogue) {
  const ConfigError e = load_error("[loop_class.x]\nbuiltin = \"medium\"\n");
  EXPECT_EQ(e.key(), "loop_class.x.builtin");
  EXPECT_THAT(e.problem(), AllOf(HasSubstr("medium"), HasSubstr("easy"), HasSubstr("pendulum")));
}

TEST(ScenarioFile, IndefiniteSigmaNamesTheKey) {
  const ConfigError e = load_error(
      "[loop_class.x]\nA = 1.0\nB = 1.0\nsigma = -1.0\nQ = 1.0\nR = 1.0\n");
  EXPECT_EQ(e.key(), "loop_class.x.sigma");
  EXPECT_THAT(e.problem(), HasSubstr("positive semi-definite"));
}

TEST(ScenarioFile, WrongDimensionNamesTheKey) {
  const ConfigError e = load_error(
      "[loop_class.x]\nA = [[1.0, 0.0], [0.0, 1.0]]\nB = [[1.0], [0.0]]\nsigma = 1.0\nQ = 1.0\n"
      "R = 1.0\n");
  EXPECT_EQ(e.key(), "loop_class.x.sigma");
  EXPECT_THAT(e.problem(), HasSubstr("must be 2x2"));
}

TEST(ScenarioFile, MissingMatrixIsRequired) {
  const ConfigError e = load_error("[loop_class.x]\nA = 1.0\nB = 1.0\nsigma = 1.0\nQ = 1.0\n");
  EXPECT_EQ(e.key(), "loop_class.x.R");
  EXPECT_THAT(e.problem(), HasSubstr("required"));
}

TEST(ScenarioFile, TwoFormsAtOnceIsAnError) {
  const ConfigError e = load_error("[loop_class.x]\nbuiltin = \"easy\"\nA = 1.0\n");
  EXPECT_EQ(e.key(), "loop_class.x");
  EXPECT_THAT(e.problem(), HasSubstr("exactly one of"));
}

TEST(ScenarioFile, BadPendulumParameterNamesTheKey) {
  const ConfigError e = load_error("[loop_class.p]\npendulum = { M = -1.0 }\n");
  EXPECT_EQ(e.key(), "loop_class.p.pendulum.M");
  const ConfigError typo = load_error("[loop_class.p]\npendulum = { mass = 1.0 }\n");
  EXPECT_EQ(typo.key(), "loop_class.p.pendulum.mass");
}

TEST(ScenarioFile, ContinuousNeedsASamplePeriod) {
  const ConfigError e = load_error(
      "[loop_class.c]\ncontinuous = { A = 1.0, B = 1.0 }\nsigma = 1\nQ = 1\nR = 1\n");
  EXPECT_EQ(e.key(), "loop_class.c.sample_period_s");
  const ConfigError negative = load_error(
      "[loop_class.c]\ncontinuous = { A = 1.0, B = 1.0 }\nsample_period_s = -1\nsigma = 1\nQ = 1\n"
      "R = 1\n");
  EXPECT_EQ(negative.key(), "loop_class.c.sample_period_s");
}

TEST(ScenarioFile, NoLoopClassIsAnError) {
  const ConfigError e = load_error("[scenario]\nname = \"empty\"\n");
  EXPECT_EQ(e.key(), "loop_class");
}

}  // namespace
}  // namespace ncsmac
