// SchedulingPolicy's defaults: no error models, views read, no ranking capability, feedback
// ignored; a policy needs only name() and select().
#include "ncsmac/mac/scheduling_policy.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace ncsmac::mac {
namespace {

// The last loop of the span, always.
class LastLoop final : public SchedulingPolicy {
 public:
  std::string_view name() const override { return "last_loop"; }
  LoopId select(TimeNs, std::uint64_t, std::span<const LoopView> loops) override {
    return loops.empty() ? no_loop : loops.back().loop;
  }
};

TEST(SchedulingPolicy, DefaultsNeedNothingAndIgnoreFeedback) {
  LastLoop policy;
  SchedulingPolicy& base = policy;
  EXPECT_FALSE(base.needs_error_models());
  EXPECT_EQ(base.ranking(), std::nullopt);
  EXPECT_TRUE(base.reads_views());
  const std::vector<LoopId> schedule{1, 2};
  base.on_poll_sent(0, 1);
  base.on_poll_answered(1, 1);
  base.on_poll_timed_out(2, 2);
  base.on_update_delivered(3, 2);
  base.on_schedule_broadcast(4, 0, schedule);
  const std::vector<LoopView> views{{1, 1, 1.0, nullptr}, {2, 5, 1.0, nullptr}};
  EXPECT_EQ(base.select(5, 0, views), 2);
  EXPECT_EQ(base.name(), "last_loop");
}

}  // namespace
}  // namespace ncsmac::mac
