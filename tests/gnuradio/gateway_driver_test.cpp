#include "gateway_driver.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <numeric>
#include <variant>
#include <vector>

#include "driver_network.hpp"
#include "ncsmac/mac/wire_format.hpp"
#include "ncsmac/testbed/app_protocol.hpp"

namespace ncsmac::radio {
namespace {

std::vector<std::uint8_t> data_frame(mac::LoopId loop, mac::NodeAddress source, Step step) {
  mac::Data data;
  data.loop_id = loop;
  data.generation_step = step;
  data.state = {0.5, 4.0};
  return mac::encode(mac::Frame{mac::MacHeader{1, source, mac::gateway_address}, data});
}

TEST(GatewayDriver, StartsAtTimeZeroWithItsFirstBeacon) {
  GatewayDriver gateway(make_mac_block_config("round_robin", "", 4, 10.0, 1, 0), {});
  EXPECT_EQ(gateway.next_wakeup(), TimeNs{0});
  DriverOutput out;
  gateway.on_phy_frame(0, data_frame(1, 1, 0), out);  // before the start: dropped
  EXPECT_EQ(gateway.counters().inputs_before_start, 1U);
  gateway.on_timer(0, out);
  EXPECT_TRUE(gateway.started());
  ASSERT_EQ(out.phy.size(), 1U);
  const mac::DecodeResult beacon = mac::decode(out.phy[0]);
  ASSERT_TRUE(beacon.ok());
  EXPECT_EQ(beacon.frame().type(), mac::FrameType::beacon);
  EXPECT_EQ(gateway.next_wakeup(), TimeNs{200 * kMillisecond});  // 20 slots of 10 ms
}

TEST(GatewayDriver, ADeliveredUpdateBecomesAnUpdateDatagramForItsController) {
  GatewayDriver gateway(make_mac_block_config("round_robin", "", 4, 10.0, 1, 0), {});
  DriverOutput out;
  gateway.on_timer(0, out);
  out.clear();
  gateway.on_phy_frame(5, data_frame(3, 3, 7), out);
  gateway.on_phy_frame(6, data_frame(3, 3, 8), out);
  ASSERT_EQ(out.app.size(), 2U);
  EXPECT_EQ(out.app[1].loop, 3);
  const auto decoded = testbed::decode_app_message(out.app[1].bytes);
  const auto& update = std::get<testbed::AppMessage>(decoded);
  EXPECT_EQ(update.type, testbed::AppMessageType::update);
  EXPECT_EQ(update.loop_id, 3);
  EXPECT_EQ(update.sequence, 1U);  // per loop, from 0
  EXPECT_EQ(update.step, 8);
  EXPECT_EQ(update.sent_ns, 6);
  EXPECT_EQ(std::vector<double>(update.values.begin(), update.values.end()),
            (std::vector<double>{0.5, 4.0}));
  EXPECT_EQ(gateway.counters().app_sent, 2U);
}

TEST(GatewayDriver, ForgedAndMalformedFramesAreCountedNotDelivered) {
  GatewayDriver gateway(make_mac_block_config("round_robin", "", 4, 10.0, 1, 0), {});
  DriverOutput out;
  gateway.on_timer(0, out);
  out.clear();
  gateway.on_phy_frame(1, data_frame(2, 3, 1), out);  // node 3 speaking for loop 2
  gateway.on_phy_frame(1, data_frame(9, 9, 1), out);  // a loop beyond N
  std::vector<std::uint8_t> cut = data_frame(1, 1, 1);
  cut.pop_back();
  gateway.on_phy_frame(1, cut, out);
  EXPECT_TRUE(out.app.empty());
  EXPECT_EQ(gateway.mac_stats().frames_rejected, 2U);
  EXPECT_EQ(gateway.counters().phy_rejected, 1U);
}

TEST(GatewayDriver, MefAndPmefNeedTheLoopsErrorModels) {
  EXPECT_THROW(GatewayDriver(make_mac_block_config("pmef", "", 2, 10.0, 1, 0), {}),
               std::invalid_argument);
  EXPECT_NO_THROW(GatewayDriver(make_mac_block_config("pmef", "", 2, 10.0, 1, 0),
                                error_models_of({"easy"}, 2)));
}

// The machines inside the blocks, end to end through their byte interfaces: a gateway and N
// nodes on an ideal channel with 1 ms airtime, in virtual time (exact, so exact expectations).
TEST(DriverNetwork, RoundRobinDeliversEverySlotOfEveryLoop) {
  // 2 s = 10 frames of 20 slots of 10 ms; RR gives each of 4 loops 5 slots a frame, and every
  // node has a sample (phase 0.5 ms) before its first slot: 50 updates per loop, in order.
  const MacBlockConfig config = make_mac_block_config("round_robin", "", 4, 10.0, 1, 0);
  const testing::NetworkResult r =
      testing::run_driver_network(config, kMillisecond, 500 * kMicrosecond, 2 * kSecond);
  EXPECT_EQ(r.updates_per_loop, (std::vector<std::uint64_t>{50, 50, 50, 50}));
  EXPECT_EQ(r.stale_updates, 0U);
  EXPECT_EQ(r.gateway.beacons_sent, 10U);
  EXPECT_EQ(r.rejected, 0U);
}

TEST(DriverNetwork, PmefAnswersEveryPollWithinTheTimeout) {
  // A poll and its answer take 2 airtimes (2 ms) and pMEF polls again at once: 2 s / 2 ms =
  // 1000 exchanges (the last one ends past 2 s when its poll leaves at 1.999 s), none timed
  // out. With four identical loops the ranks tie often and ties go to the lowest loop id
  // (mac/polling_gateway.hpp), so the split is uneven; no loop may starve: each is polled at
  // least once per two sampling periods (≥ 100 of the run's 200).
  const MacBlockConfig config = make_mac_block_config("pmef", "", 4, 10.0, 1, 0);
  const testing::NetworkResult r =
      testing::run_driver_network(config, kMillisecond, 500 * kMicrosecond, 2 * kSecond);
  const std::uint64_t total =
      std::accumulate(r.updates_per_loop.begin(), r.updates_per_loop.end(), std::uint64_t{0});
  EXPECT_EQ(total, 999U);
  EXPECT_EQ(r.gateway.poll_round_trips, 999U);
  EXPECT_EQ(r.gateway.poll_timeouts, 0U);
  for (std::uint64_t n : r.updates_per_loop) EXPECT_GE(n, 100U);
  EXPECT_EQ(r.rejected, 0U);
}

}  // namespace
}  // namespace ncsmac::radio
