// gateway_loop_views: one view per loop with the tracker's Δ̃, r_ch and the error model.
//
//   time (ms)  0 ........ 25        40
//   loop 1     poll, data(ν = 2)    views read at 40 ms: Δ̃₁ = 1 + ⌊15/10⌋ = 2, r₁ = (1+1)/(1+1)
//   loop 2     poll, poll           (no data)            Δ̃₂ = 1 + ⌊40/10⌋ = 5, r₂ = 1/3
#include "ncsmac/mac/gateway_loop_views.hpp"

#include <gtest/gtest.h>

namespace ncsmac::mac {
namespace {

TEST(GatewayLoopViews, OneViewPerLoopFromTrackerReliabilityAndModels) {
  GatewayAgeTracker ages(2, 10 * kMillisecond);
  ChannelReliability reliability(2);
  reliability.on_poll_sent(0, 1);
  reliability.on_poll_sent(0, 2);
  reliability.on_poll_sent(10 * kMillisecond, 2);
  reliability.on_data_received(25 * kMillisecond, 1);
  ages.on_data(25 * kMillisecond, 1, 2);
  const ErrorModel easy(Matrix::Constant(1, 1, 1.0), Matrix::Constant(1, 1, 1.0));
  const std::vector<const ErrorModel*> models = {&easy, &easy};

  const std::vector<LoopView> views = gateway_loop_views(40 * kMillisecond, ages, reliability, models);
  ASSERT_EQ(views.size(), 2u);
  EXPECT_EQ(views[0].loop, 1);
  EXPECT_EQ(views[0].estimated_age, 2);
  EXPECT_EQ(views[0].reliability, 1.0);
  EXPECT_EQ(views[0].error_model, &easy);
  EXPECT_EQ(views[1].loop, 2);
  EXPECT_EQ(views[1].estimated_age, 5);
  EXPECT_DOUBLE_EQ(views[1].reliability, 1.0 / 3.0);

  const std::vector<LoopView> without = gateway_loop_views(40 * kMillisecond, ages, reliability, {});
  EXPECT_EQ(without[1].error_model, nullptr);
}

}  // namespace
}  // namespace ncsmac::mac
