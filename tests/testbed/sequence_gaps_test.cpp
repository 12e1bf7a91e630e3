#include "ncsmac/testbed/sequence_gaps.hpp"

#include <gtest/gtest.h>

namespace ncsmac::testbed {
namespace {

TEST(SequenceGaps, SkippedNumbersAreLostLateOnesAreNot) {
  SequenceGaps gaps;
  EXPECT_TRUE(gaps.observe(1, 0));
  EXPECT_TRUE(gaps.observe(1, 1));
  EXPECT_TRUE(gaps.observe(1, 4));  // 2 and 3 lost
  EXPECT_EQ(gaps.lost(), 2u);
  EXPECT_FALSE(gaps.observe(1, 3));  // reordered: it came after all
  EXPECT_FALSE(gaps.observe(1, 4));  // duplicate
  EXPECT_EQ(gaps.late(), 2u);
  EXPECT_EQ(gaps.lost(), 2u);
}

TEST(SequenceGaps, SendersAreCountedApartAndStartAtZero) {
  SequenceGaps gaps;
  gaps.observe(1, 0);
  gaps.observe(2, 3);  // sender 2's 0..2 never came
  gaps.observe(1, 1);
  EXPECT_EQ(gaps.lost(), 3u);
}

}  // namespace
}  // namespace ncsmac::testbed
