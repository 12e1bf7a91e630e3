// The testbed fuzzers' seed corpora (fuzz/corpus_app/, fuzz/corpus_air/, read by
// scripts/fuzz-decode): each seed file must hold exactly the encoding the tests name. Run
// testbed_tests with NCSMAC_WRITE_FUZZ_CORPUS=1 to rewrite them after a format change.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace ncsmac::testbed {

inline void expect_fuzz_seed(const std::string& corpus, const std::string& name,
                             const std::vector<std::uint8_t>& expected) {
  const std::string path = std::string(NCSMAC_SOURCE_DIR) + "/fuzz/" + corpus + "/" + name + ".bin";
  if (std::getenv("NCSMAC_WRITE_FUZZ_CORPUS") != nullptr) {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(expected.data()),  // NOLINT: byte I/O
              static_cast<std::streamsize>(expected.size()));
    ASSERT_TRUE(out.good()) << path;
    return;
  }
  std::ifstream in(path, std::ios::binary);
  ASSERT_TRUE(in.good()) << path << " is missing; rerun with NCSMAC_WRITE_FUZZ_CORPUS=1";
  const std::vector<std::uint8_t> stored{std::istreambuf_iterator<char>(in),
                                         std::istreambuf_iterator<char>()};
  EXPECT_EQ(stored, expected) << path << " is stale; rerun with NCSMAC_WRITE_FUZZ_CORPUS=1";
}

}  // namespace ncsmac::testbed
