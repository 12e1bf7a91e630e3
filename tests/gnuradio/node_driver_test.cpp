#include "node_driver.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <variant>
#include <vector>

#include "ncsmac/mac/wire_format.hpp"
#include "ncsmac/testbed/app_protocol.hpp"

namespace ncsmac::radio {
namespace {

std::vector<std::uint8_t> message(testbed::AppMessageType type, mac::LoopId loop, Step step) {
  testbed::AppMessage m;
  m.type = type;
  m.loop_id = loop;
  m.step = step;
  m.values = {1.5, -2.25};
  return testbed::encode(m);
}

std::vector<std::uint8_t> poll(mac::LoopId loop) {
  return mac::encode(mac::Frame{mac::MacHeader{3, mac::gateway_address, mac::node_address(loop)},
                                mac::Poll{loop}});
}

TEST(NodeDriver, APollSendsTheLoopsLatestSampleAsAWireFormatFrame) {
  NodeDriver node(make_mac_block_config("pmef", "", 3, 10.0, 1, 0), 2);
  DriverOutput out;
  node.on_app_datagram(10, message(testbed::AppMessageType::sample, 2, 4), out);
  node.on_app_datagram(20, message(testbed::AppMessageType::sample, 2, 5), out);
  EXPECT_TRUE(out.empty());
  node.on_phy_frame(30, poll(2), out);
  ASSERT_EQ(out.phy.size(), 1U);
  const mac::DecodeResult sent = mac::decode(out.phy[0]);
  ASSERT_TRUE(sent.ok());
  const auto& data = std::get<mac::Data>(sent.frame().payload);
  EXPECT_EQ(data.loop_id, 2);
  EXPECT_EQ(data.generation_step, 5);  // LCFS: the freshest sample
  EXPECT_EQ(data.update_sequence, 1U);
  EXPECT_EQ(std::vector<double>(data.state.begin(), data.state.end()),
            (std::vector<double>{1.5, -2.25}));
  EXPECT_EQ(node.counters().app_received, 2U);
  EXPECT_EQ(node.counters().phy_received, 1U);
  EXPECT_EQ(node.counters().phy_sent, 1U);
  EXPECT_EQ(node.mac_stats().data_frames_sent, 1U);
}

TEST(NodeDriver, MessagesOfAnotherTypeOrLoopAndGarbageAreCountedAndChangeNothing) {
  NodeDriver node(make_mac_block_config("pmef", "", 3, 10.0, 1, 0), 2);
  DriverOutput out;
  node.on_app_datagram(1, message(testbed::AppMessageType::sample, 3, 1), out);  // loop 3's
  node.on_app_datagram(1, message(testbed::AppMessageType::update, 2, 1), out);  // not a sample
  node.on_app_datagram(1, std::vector<std::uint8_t>{'N', 'C', 'A', 'P'}, out);   // truncated
  EXPECT_EQ(node.counters().app_rejected, 3U);
  EXPECT_EQ(node.counters().app_received, 0U);

  std::vector<std::uint8_t> corrupted = poll(2);
  corrupted[4] ^= 0x01U;
  node.on_phy_frame(2, corrupted, out);
  node.on_phy_frame(2, {}, out);
  EXPECT_EQ(node.counters().phy_rejected, 2U);
  EXPECT_EQ(node.counters()
                .phy_rejected_by_reason[static_cast<std::size_t>(mac::DecodeErrorCode::bad_crc)],
            1U);
  EXPECT_EQ(node.counters()
                .phy_rejected_by_reason[static_cast<std::size_t>(mac::DecodeErrorCode::truncated)],
            1U);
  // Polled now, the node has no sample to send: the rejected messages left nothing behind.
  node.on_phy_frame(3, poll(2), out);
  EXPECT_TRUE(out.phy.empty());
  EXPECT_EQ(node.mac_stats().updates_received, 0U);
}

TEST(NodeDriver, RandomBytesOnEveryInputAreCountedNeverThrown) {
  // Random bytes essentially never form a frame with a valid CRC-16 (2^-16 per try at best) or
  // an exact app message, so all 2 × 2000 are refused; the point is that none throws.
  NodeDriver node(make_mac_block_config("slotted_aloha", "", 4, 10.0, 1, 0), 1);
  DriverOutput out;
  std::mt19937_64 random(15);
  for (int i = 0; i < 2000; ++i) {
    std::vector<std::uint8_t> bytes(random() % 80);
    for (auto& b : bytes) b = static_cast<std::uint8_t>(random());
    if (!bytes.empty() && i % 2 == 0) bytes[0] = mac::wire_format_version;
    EXPECT_NO_THROW(node.on_phy_frame(i, bytes, out));
    EXPECT_NO_THROW(node.on_app_datagram(i, bytes, out));
  }
  EXPECT_EQ(node.counters().phy_rejected + node.counters().phy_received, 2000U);
  EXPECT_EQ(node.counters().app_rejected, 2000U);
}

TEST(NodeDriver, InputsBeforeTimeZeroAreDroppedAndCounted) {
  NodeDriver node(make_mac_block_config("pmef", "", 3, 10.0, 1, 0), 1);
  DriverOutput out;
  node.on_app_datagram(-5, message(testbed::AppMessageType::sample, 1, 0), out);
  node.on_phy_frame(-4, poll(1), out);
  EXPECT_EQ(node.counters().inputs_before_start, 2U);
  EXPECT_EQ(node.mac_stats().updates_received, 0U);
  EXPECT_EQ(node.mac_stats().frames_received, 0U);
}

TEST(NodeDriver, ALoopOutsideTheNetworkIsRefused) {
  const MacBlockConfig config = make_mac_block_config("pmef", "", 3, 10.0, 1, 0);
  EXPECT_THROW(NodeDriver(config, 0), std::invalid_argument);
  EXPECT_THROW(NodeDriver(config, 4), std::invalid_argument);
  EXPECT_THROW(NodeDriver(config, 70000), std::invalid_argument);
}

}  // namespace
}  // namespace ncsmac::radio
