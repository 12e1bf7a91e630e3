// TomlReader: strict reading of one table, errors that name the file and the dotted key.
#include "ncsmac/scenario/toml_reader.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "scenario/scenario_test_support.hpp"

namespace ncsmac {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

toml::table parse(const std::string& text) { return toml::parse(text); }

TEST(TomlReader, ReadsNumbersIntegersAndStrings) {
  const toml::table t = parse("a = 1.5\nb = 2\nc = \"x\"\n");
  TomlReader reader(t, "f.toml", "top");
  EXPECT_EQ(reader.number("a"), 1.5);
  EXPECT_EQ(reader.number("b"), 2.0);  // an integer is also a number
  EXPECT_EQ(reader.integer("b"), 2);
  EXPECT_EQ(reader.string("c"), "x");
  EXPECT_EQ(reader.number("missing"), std::nullopt);
  EXPECT_NO_THROW(reader.finish({"a", "b", "c"}));
}

TEST(TomlReader, WrongTypeNamesFileAndDottedKey) {
  const toml::table t = parse("a = \"text\"\n");
  TomlReader reader(t, "f.toml", "loop_class.easy");
  try {
    (void)reader.number("a");
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "f.toml");
    EXPECT_EQ(e.key(), "loop_class.easy.a");
    EXPECT_THAT(e.what(), AllOf(HasSubstr("f.toml"), HasSubstr("loop_class.easy.a"),
                                HasSubstr("must be a number")));
  }
}

TEST(TomlReader, IntegerRejectsFraction) {
  const toml::table t = parse("n = 1.5\n");
  TomlReader reader(t, "f.toml", "");
  EXPECT_THROW((void)reader.integer("n"), ConfigError);
}

TEST(TomlReader, UnknownKeyListsTheAllowedOnes) {
  const toml::table t = parse("a = 1\ntypo = 2\n");
  TomlReader reader(t, "f.toml", "scenario");
  (void)reader.number("a");
  try {
    reader.finish({"a", "b"});
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "scenario.typo");
    EXPECT_THAT(e.problem(), AllOf(HasSubstr("unknown key"), HasSubstr("a, b")));
  }
}

TEST(TomlReader, MatrixFromNumberRowsAndDiagonal) {
  const toml::table t =
      parse("s = 2.5\nm = [[1, 2], [3, 4.5]]\nd = { diag = [1, 0, 3] }\n");
  TomlReader reader(t, "f.toml", "");
  EXPECT_EQ(*reader.matrix("s"), Matrix::Constant(1, 1, 2.5));
  Matrix expected(2, 2);
  expected << 1, 2, 3, 4.5;
  EXPECT_EQ(*reader.matrix("m"), expected);
  EXPECT_EQ(*reader.matrix("d"), Matrix(Vector{{1.0, 0.0, 3.0}}.asDiagonal()));
}

TEST(TomlReader, RaggedOrFlatMatrixIsRejectedWithTheAllowedForms) {
  for (const char* text : {"m = [[1, 2], [3]]\n", "m = [1, 2]\n", "m = []\n", "m = [[1, \"x\"]]\n",
                           "m = { diag = [] }\n", "m = { diagonal = [1] }\n", "m = true\n"}) {
    const toml::table t = parse(text);
    TomlReader reader(t, "f.toml", "c");
    try {
      (void)reader.matrix("m");
      FAIL() << "accepted " << text;
    } catch (const ConfigError& e) {
      EXPECT_THAT(e.key(), HasSubstr("c.m")) << text;
    }
  }
}

TEST(TomlReader, KeysComeInFileOrder) {
  const toml::table t = parse("[z]\n[a]\n[m]\n");
  const TomlReader reader(t, "f.toml", "");
  EXPECT_EQ(reader.keys_in_file_order(), (std::vector<std::string>{"z", "a", "m"}));
}

TEST(TomlReader, SyntaxErrorNamesFileAndLine) {
  const std::string file = testing::write_temp_toml("a = 1\nb = = 2\n");
  try {
    (void)parse_toml_file(file);
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), file);
    EXPECT_THAT(e.problem(), HasSubstr("line 2"));
  }
}

TEST(TomlReader, MissingFileIsAConfigError) {
  EXPECT_THROW((void)parse_toml_file("/nonexistent/ncsmac.toml"), ConfigError);
}

}  // namespace
}  // namespace ncsmac
