// --set assignments: TOML values, bare words as strings, created tables, and value texts
// that parse back to the same value.
#include "ncsmac/scenario/toml_override.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "ncsmac/core/config_error.hpp"

namespace ncsmac {
namespace {

using ::testing::HasSubstr;

TEST(TomlOverride, ValuesAreTomlAndBareWordsAreStrings) {
  toml::table root;
  apply_override(root, "network.loops=15");
  apply_override(root, "protocol.name=mef");
  apply_override(root, "run.trace_loops=[1, 2]");
  EXPECT_EQ(root["network"]["loops"].value<std::int64_t>(), 15);
  EXPECT_EQ(root["protocol"]["name"].value<std::string>(), "mef");
  ASSERT_NE(root["run"]["trace_loops"].as_array(), nullptr);
  EXPECT_EQ(root["run"]["trace_loops"].as_array()->size(), 2u);
}

TEST(TomlOverride, ValueTextsParseBackToTheSameValue) {
  const toml::table source = toml::parse(R"(a = "pmef"
b = 2.5
c = [["easy"], ["easy", "hard"]]
d = { first = 2, last = 15 })");
  for (const char* key : {"a", "b", "c", "d"}) {
    toml::table copy;
    apply_override(copy, std::string("x=") + toml_value_text(*source.get(key)));
    EXPECT_EQ(copy.get("x")->type(), source.get(key)->type()) << key;
    EXPECT_EQ(toml_value_text(*copy.get("x")), toml_value_text(*source.get(key))) << key;
  }
  EXPECT_EQ(toml_value_text(*source.get("a")), "\"pmef\"");
  EXPECT_EQ(toml_value_text(*source.get("b")), "2.5");
}

TEST(TomlOverride, MalformedAssignmentsAreErrors) {
  toml::table root{{"network", 3}};
  EXPECT_THAT([&] { apply_override(root, "loops"); }, ::testing::ThrowsMessage<ConfigError>(HasSubstr("expected key=value")));
  EXPECT_THAT([&] { apply_override(root, "=3"); }, ::testing::ThrowsMessage<ConfigError>(HasSubstr("expected key=value")));
  EXPECT_THAT([&] { apply_override(root, "network.loops=3"); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("network is not a table")));
}

}  // namespace
}  // namespace ncsmac
