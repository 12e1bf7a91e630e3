// Writes scenario text to a temporary file for the loaders under test.
#pragma once

#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <string>

namespace ncsmac::testing {

inline std::string write_temp_toml(const std::string& text) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path path = std::filesystem::temp_directory_path() /
                                     (std::string("ncsmac_") + info->test_suite_name() + "_" +
                                      info->name() + ".toml");
  std::ofstream(path) << text;
  return path.string();
}

}  // namespace ncsmac::testing
