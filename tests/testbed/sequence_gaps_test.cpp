#include "ncsmac/testbed/sequence_gaps.hpp"

#include <gtest/gtest.h>

namespace ncsmac::testbed {
namespace {

TEST(SequenceGaps, SkippedNumbersAreLostUntilTheyComeLate) {
  SequenceGaps gaps;
  EXPECT_EQ(gaps.observe(1, 0), SequenceVerdict::fresh);
  EXPECT_EQ(gaps.observe(1, 1), SequenceVerdict::fresh);
  EXPECT_EQ(gaps.observe(1, 4), SequenceVerdict::fresh);  // 2 and 3 skipped
  EXPECT_EQ(gaps.lost(), 2u);
  EXPECT_EQ(gaps.observe(1, 3), SequenceVerdict::reordered);  // it came after all
  EXPECT_EQ(gaps.lost(), 1u);
  EXPECT_EQ(gaps.reordered(), 1u);
  EXPECT_EQ(gaps.duplicates(), 0u);
}

TEST(SequenceGaps, ANumberSeenBeforeIsADuplicate) {
  SequenceGaps gaps;
  gaps.observe(1, 0);
  gaps.observe(1, 1);
  gaps.observe(1, 3);
  EXPECT_EQ(gaps.observe(1, 3), SequenceVerdict::duplicate);  // the latest, again
  EXPECT_EQ(gaps.observe(1, 1), SequenceVerdict::duplicate);  // an older one, again
  EXPECT_EQ(gaps.observe(1, 2), SequenceVerdict::reordered);
  EXPECT_EQ(gaps.observe(1, 2), SequenceVerdict::duplicate);  // the late one, again
  EXPECT_EQ(gaps.duplicates(), 3u);
  EXPECT_EQ(gaps.reordered(), 1u);
  EXPECT_EQ(gaps.lost(), 0u);
  EXPECT_FALSE(SequenceGaps::use(SequenceVerdict::duplicate));
  EXPECT_FALSE(SequenceGaps::use(SequenceVerdict::reordered));
  EXPECT_TRUE(SequenceGaps::use(SequenceVerdict::fresh));
  EXPECT_TRUE(SequenceGaps::use(SequenceVerdict::restart));
}

// The window remembers the last 64 numbers: the 64th below the highest is still known, the
// 65th is taken for a restarted sender.
TEST(SequenceGaps, TheWindowIsTheLast64Numbers) {
  SequenceGaps gaps;
  for (std::uint32_t k = 0; k < 200; ++k) gaps.observe(1, k);
  EXPECT_EQ(gaps.observe(1, 199 - 63), SequenceVerdict::duplicate);
  EXPECT_EQ(gaps.observe(1, 199 - 64), SequenceVerdict::restart);
  EXPECT_EQ(gaps.observe(1, 199 - 63), SequenceVerdict::fresh);  // counting from the restart
  EXPECT_EQ(gaps.restarts(), 1u);
}

// A big skip forgets the window: numbers before it are neither seen nor counted twice.
TEST(SequenceGaps, ASkipOfMoreThanTheWindowClearsIt) {
  SequenceGaps gaps;
  gaps.observe(1, 0);
  gaps.observe(1, 100);
  EXPECT_EQ(gaps.lost(), 99u);
  EXPECT_EQ(gaps.observe(1, 99), SequenceVerdict::reordered);
  EXPECT_EQ(gaps.observe(1, 37), SequenceVerdict::reordered);  // 63 below 100
  EXPECT_EQ(gaps.lost(), 97u);
}

TEST(SequenceGaps, ASenderStartingOverAtZeroIsARestart) {
  SequenceGaps gaps;
  for (std::uint32_t k = 0; k < 10; ++k) gaps.observe(1, k);
  EXPECT_EQ(gaps.observe(1, 0), SequenceVerdict::restart);
  EXPECT_EQ(gaps.observe(1, 1), SequenceVerdict::fresh);
  EXPECT_EQ(gaps.restarts(), 1u);
  EXPECT_EQ(gaps.lost(), 0u);
}

TEST(SequenceGaps, SendersAreCountedApartAndStartAtZero) {
  SequenceGaps gaps;
  gaps.observe(1, 0);
  gaps.observe(2, 3);  // sender 2's 0..2 never came
  gaps.observe(1, 1);
  EXPECT_EQ(gaps.lost(), 3u);
}

TEST(SequenceGaps, CountsGoIntoAReport) {
  SequenceGaps gaps;
  gaps.observe(1, 0);
  gaps.observe(1, 0);  // a duplicate of the first: taken for a restart
  gaps.observe(1, 2);
  gaps.observe(1, 2);
  std::map<std::string, std::uint64_t> counters;
  gaps.count_into(counters);
  EXPECT_EQ(counters.at("datagrams_lost"), 1u);
  EXPECT_EQ(counters.at("datagrams_reordered"), 0u);
  EXPECT_EQ(counters.at("datagrams_duplicated"), 1u);
  EXPECT_EQ(counters.at("sender_restarts"), 1u);
}

}  // namespace
}  // namespace ncsmac::testbed
