// Tests for src/core/config_error.cpp: the two error types carry the pieces a user needs to
// fix an input (file, key, problem; or the offending matrix) and format them into what().
#include "ncsmac/core/config_error.hpp"

#include <gtest/gtest.h>
#include <stdexcept>
#include <string>

namespace ncsmac {
namespace {

TEST(ConfigError, KeepsFileKeyAndProblemAndFormatsThem) {
  const ConfigError error("scenario.toml", "loop_class.easy.A", "must be a 1x1 matrix");
  EXPECT_EQ(error.file(), "scenario.toml");
  EXPECT_EQ(error.key(), "loop_class.easy.A");
  EXPECT_EQ(error.problem(), "must be a 1x1 matrix");
  EXPECT_STREQ(error.what(), "scenario.toml: loop_class.easy.A: must be a 1x1 matrix");
}

TEST(ConfigError, EmptyKeyIsReportedAsTopLevel) {
  const ConfigError error("scenario.toml", "", "is not valid TOML");
  EXPECT_EQ(error.key(), "");
  EXPECT_STREQ(error.what(), "scenario.toml: (top level): is not valid TOML");
}

TEST(ConfigError, IsARuntimeError) {
  // Callers catch it as std::runtime_error at the top level of the command-line tool.
  EXPECT_THROW(throw ConfigError("f", "k", "p"), std::runtime_error);
}

TEST(ModelError, NamesTheFieldAndFormatsTheProblem) {
  const ModelError error("sigma", "must be symmetric");
  EXPECT_EQ(error.field(), "sigma");
  EXPECT_STREQ(error.what(), "sigma: must be symmetric");
}

TEST(ModelError, IsAnInvalidArgument) {
  EXPECT_THROW(throw ModelError("A", "must be square"), std::invalid_argument);
}

}  // namespace
}  // namespace ncsmac
