// A test expectation shared by the polling tests: a status update carried through a MAC
// unchanged, its state compared bit for bit.
#pragma once

#include <gtest/gtest.h>

#include <bit>
#include <cstddef>
#include <cstdint>

#include "ncsmac/mac/frame.hpp"

namespace ncsmac::mac {

// `got` is `want`, the state bit for bit (NaN payloads included). Fatal when the state
// sizes differ: call it inside ASSERT_NO_FATAL_FAILURE to stop the test there.
inline void expect_same_update(const Data& got, const Data& want) {
  EXPECT_EQ(got.loop_id, want.loop_id);
  EXPECT_EQ(got.update_sequence, want.update_sequence);
  EXPECT_EQ(got.generation_step, want.generation_step);
  ASSERT_EQ(got.state.size(), want.state.size());
  for (std::size_t j = 0; j < got.state.size(); ++j) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(got.state[j]),
              std::bit_cast<std::uint64_t>(want.state[j]));
  }
}

}  // namespace ncsmac::mac
