// Tests for src/control/loop_catalogue.cpp: the paper's loop classes by name (section
// "Experimental Results and Evaluation": A = 1.0/1.1/1.2, B = Σ = 1, Q = 100, R = 1; and
// the inverted pendulum of the case study).
#include "ncsmac/control/loop_catalogue.hpp"

#include <gtest/gtest.h>
#include <stdexcept>
#include <string>

#include "fixture_support.hpp"
#include "ncsmac/control/inverted_pendulum.hpp"

namespace ncsmac {
namespace {

using testing::fixture_matrix;
using testing::fixture_path;
using testing::relative_difference;

const toml::table& fixture_case(const std::string& file, const std::string& name) {
  static const toml::table zoh = toml::parse_file(fixture_path("control/zoh.toml"));
  static const toml::table dare = toml::parse_file(fixture_path("control/dare.toml"));
  const toml::table& fixture = file == "zoh" ? zoh : dare;
  for (const toml::node& node : *fixture["case"].as_array()) {
    const toml::table& c = *node.as_table();
    if (c["name"].value<std::string>() == name) return c;
  }
  throw std::runtime_error(file + " has no case " + name);
}

TEST(LoopCatalogue, NamesAreTheFiveClasses) {
  const auto names = builtin_loop_class_names();
  ASSERT_EQ(names.size(), 5U);
  EXPECT_EQ(names[0], "easy");
  EXPECT_EQ(names[1], "mid");
  EXPECT_EQ(names[2], "hard");
  EXPECT_EQ(names[3], "pendulum");
  EXPECT_EQ(names[4], "pendulum_physical");
  for (std::string_view name : names) {
    const LoopClass loop = builtin_loop_class(name);
    EXPECT_EQ(loop.name, name);
    EXPECT_FALSE(loop.description.empty()) << name;
  }
}

TEST(LoopCatalogue, UnknownNameListsTheAllowedOnes) {
  try {
    builtin_loop_class("medium");
    FAIL() << "no exception";
  } catch (const std::out_of_range& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("medium"), std::string::npos) << what;
    EXPECT_NE(what.find("pendulum_physical"), std::string::npos) << what;
  }
  EXPECT_THROW(builtin_loop_class(""), std::out_of_range);
  EXPECT_THROW(builtin_loop_class("Easy"), std::out_of_range);
}

TEST(LoopCatalogue, ScalarClassesAreThePapers) {
  const std::pair<const char*, double> classes[] = {{"easy", 1.0}, {"mid", 1.1}, {"hard", 1.2}};
  for (const auto& [name, a] : classes) {
    const LtiSystem s = builtin_loop_class(name).system;
    ASSERT_EQ(s.state_dim(), 1) << name;
    ASSERT_EQ(s.input_dim(), 1) << name;
    EXPECT_EQ(s.A()(0, 0), a) << name;
    EXPECT_EQ(s.B()(0, 0), 1.0) << name;
    EXPECT_EQ(s.sigma()(0, 0), 1.0) << name;
    EXPECT_EQ(s.Q()(0, 0), 100.0) << name;
    EXPECT_EQ(s.R()(0, 0), 1.0) << name;
  }
}

TEST(LoopCatalogue, PendulumUsesPrintedMatrices) {
  const LtiSystem s = builtin_loop_class("pendulum").system;
  const toml::table& c = fixture_case("dare", "pendulum_printed");
  EXPECT_EQ(s.A(), fixture_matrix(c["A"]));
  EXPECT_EQ(s.B(), fixture_matrix(c["B"]));
  EXPECT_EQ(s.Q(), fixture_matrix(c["Q"]));
  EXPECT_EQ(s.R(), fixture_matrix(c["R"]));
  EXPECT_EQ(s.sigma(), paper_pendulum_sigma());
}

TEST(LoopCatalogue, PendulumPhysicalIsTheExactHold) {
  const LtiSystem s = builtin_loop_class("pendulum_physical").system;
  const toml::table& c = fixture_case("zoh", "pendulum_physical");
  // Padé expm on both sides, see zero_order_hold_test.
  EXPECT_LT(relative_difference(s.A(), fixture_matrix(c["Ad"])), 1e-12);
  EXPECT_LT(relative_difference(s.B(), fixture_matrix(c["Bd"])), 1e-12);
  EXPECT_EQ(s.sigma(), paper_pendulum_sigma());
  EXPECT_EQ(s.Q(), paper_pendulum_Q());
  EXPECT_EQ(s.R(), paper_pendulum_R());
  EXPECT_EQ(kPaperSamplePeriodS, 0.01);
}

}  // namespace
}  // namespace ncsmac
