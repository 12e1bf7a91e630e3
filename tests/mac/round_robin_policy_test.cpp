// RoundRobinPolicy: grant g goes to loop (g mod N) + 1 (eq. roundrobin), whatever the views.
#include "ncsmac/mac/round_robin_policy.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "ncsmac/mac/frame_schedule.hpp"

namespace ncsmac::mac {
namespace {

TEST(RoundRobinPolicy, GrantGGoesToLoopGModNPlusOne) {
  RoundRobinPolicy policy;
  EXPECT_EQ(policy.name(), "round_robin");
  EXPECT_FALSE(policy.needs_error_models());
  EXPECT_EQ(policy.ranking(), std::nullopt);
  EXPECT_FALSE(policy.reads_views());  // the beacon schedule then passes only the loop ids
  const std::vector<LoopView> views{
      {1, 9, 0.1, nullptr}, {2, 1, 1.0, nullptr}, {3, 0, 1.0, nullptr}};
  for (std::uint64_t grant = 0; grant < 100; ++grant) {
    EXPECT_EQ(policy.select(0, grant, views), round_robin_loop(grant, 3)) << "grant " << grant;
  }
  EXPECT_EQ(policy.select(0, 4, views), 2);
  EXPECT_EQ(policy.select(0, 3'000'000'002, views), 3);
  EXPECT_EQ(policy.select(0, 7, std::vector<LoopView>{}), no_loop);
}

}  // namespace
}  // namespace ncsmac::mac
