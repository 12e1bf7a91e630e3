#include "ncsmac/testbed/timing_samples.hpp"

#include <gtest/gtest.h>

#include <numeric>

namespace ncsmac::testbed {
namespace {

// 1..100 shuffled: the nearest-rank p-th percentile of 1..100 is p itself.
TEST(TimingSamples, NearestRankPercentilesOfOneToHundred) {
  TimingSamples samples;
  for (std::int64_t k = 0; k < 100; ++k) samples.add((k * 37) % 100 + 1);
  const TimingSummary s = samples.summary();
  EXPECT_EQ(s.count, 100u);
  EXPECT_EQ(s.p50_ns, 50);
  EXPECT_EQ(s.p99_ns, 99);
  EXPECT_EQ(s.max_ns, 100);
}

TEST(TimingSamples, SmallAndEmptySets) {
  EXPECT_EQ(nearest_rank_percentile({}, 50), 0);
  EXPECT_EQ(nearest_rank_percentile({7}, 99), 7);
  EXPECT_EQ(nearest_rank_percentile({1, 2, 3}, 50), 2);  // rank ⌈1.5⌉ = 2
  EXPECT_EQ(nearest_rank_percentile({1, 2, 3}, 99), 3);
  EXPECT_THROW(nearest_rank_percentile({1}, 0), std::invalid_argument);
  EXPECT_EQ(TimingSamples{}.summary().count, 0u);
}

TEST(TimingSamples, MergeKeepsEverySample) {
  TimingSamples a, b;
  a.add(1);
  b.add(5);
  b.add(3);
  a.merge(b);
  EXPECT_EQ(a.size(), 3u);
  EXPECT_EQ(a.summary().max_ns, 5);
}

}  // namespace
}  // namespace ncsmac::testbed
