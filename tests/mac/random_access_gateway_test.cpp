// RandomAccessGateway: beacons every frame of slots (SA, ADRA), ACKs (ADRA), and the delivery
// of every data frame from a valid loop.
//
//   time (ms)   7          207         407         607 due, woken at 650     807
//   GW          B(slot 0)  B(slot 20)  B(slot 40)  B(slot 60) at 650         B(slot 80)
//               start
//   nodes       D(loop 2) at any time → deliver it, and (ADRA) ACK(loop 2) to node 2
#include "ncsmac/mac/random_access_gateway.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "ncsmac/mac/wire_format.hpp"
#include "random_access_test_support.hpp"

namespace ncsmac::mac {
namespace {

using testing::update;

Frame data_frame(LoopId loop, Step step, std::uint32_t update_sequence, NodeAddress source,
                 NodeAddress destination = gateway_address) {
  return Frame{MacHeader{9, source, destination}, update(loop, step, update_sequence)};
}

Frame data_frame(LoopId loop, Step step, std::uint32_t update_sequence) {
  return data_frame(loop, step, update_sequence, node_address(loop));
}

void expect_beacon(const Frame& frame, std::uint16_t sequence, std::uint64_t slot_index) {
  EXPECT_EQ(frame.header.sequence, sequence);
  EXPECT_EQ(frame.header.source, gateway_address);
  EXPECT_EQ(frame.header.destination, broadcast_address);
  const auto* beacon = std::get_if<Beacon>(&frame.payload);
  ASSERT_NE(beacon, nullptr);
  EXPECT_EQ(beacon->frame_length_slots, 20);
  EXPECT_EQ(beacon->slot_duration_us, 10'000u);
  EXPECT_EQ(beacon->slot_index, slot_index);
  EXPECT_TRUE(beacon->schedule.empty());
  EXPECT_EQ(frame_problem(frame), std::nullopt);
}

TEST(RandomAccessGateway, BeaconTimingAndContents) {
  RandomAccessGateway gateway(slotted_aloha_gateway_config(4));
  EXPECT_EQ(gateway.next_wakeup(), std::nullopt);  // before start
  EXPECT_EQ(gateway.frame_duration(), 200 * kMillisecond);
  MacActions out;
  gateway.start(7 * kMillisecond, out);
  ASSERT_EQ(out.transmit.size(), 1u);
  expect_beacon(out.transmit[0], 0, 0);
  EXPECT_EQ(gateway.next_wakeup(), 207 * kMillisecond);
  out.clear();
  gateway.handle_timer(207 * kMillisecond - 1, out);  // early
  EXPECT_TRUE(out.empty());
  gateway.handle_timer(207 * kMillisecond, out);
  ASSERT_EQ(out.transmit.size(), 1u);
  expect_beacon(out.transmit[0], 1, 20);
  EXPECT_EQ(gateway.next_wakeup(), 407 * kMillisecond);
  out.clear();
  gateway.handle_timer(407 * kMillisecond, out);
  ASSERT_EQ(out.transmit.size(), 1u);
  expect_beacon(out.transmit[0], 2, 40);
  out.clear();
  // A runtime that wakes the GW late: the beacon of the frame containing `now`, grid kept.
  gateway.handle_timer(650 * kMillisecond, out);
  ASSERT_EQ(out.transmit.size(), 1u);
  expect_beacon(out.transmit[0], 3, 60);
  EXPECT_EQ(gateway.next_wakeup(), 807 * kMillisecond);
  EXPECT_EQ(gateway.stats().beacons_sent, 4u);
  EXPECT_TRUE(out.deliver.empty());
}

TEST(RandomAccessGateway, FrameLengthAndSlotDurationAreConfigurable) {
  RandomAccessGatewayConfig config = slotted_aloha_gateway_config(2);
  config.frame_length_slots = 5;
  config.slot_duration = 4 * kMillisecond;
  RandomAccessGateway gateway(config);
  MacActions out;
  gateway.start(0, out);
  EXPECT_EQ(gateway.next_wakeup(), 20 * kMillisecond);
  gateway.handle_timer(20 * kMillisecond, out);
  ASSERT_EQ(out.transmit.size(), 2u);
  const auto& beacon = std::get<Beacon>(out.transmit[1].payload);
  EXPECT_EQ(beacon.frame_length_slots, 5);
  EXPECT_EQ(beacon.slot_duration_us, 4'000u);
  EXPECT_EQ(beacon.slot_index, 5u);
}

TEST(RandomAccessGateway, AlohaSendsNoBeaconsAndNoAcks) {
  RandomAccessGateway gateway(aloha_gateway_config(3));
  MacActions out;
  gateway.start(0, out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(gateway.next_wakeup(), std::nullopt);
  gateway.handle_timer(kSecond, out);
  EXPECT_TRUE(out.empty());
  gateway.handle_frame(kSecond + 5, data_frame(3, 11, 12), out);
  EXPECT_TRUE(out.transmit.empty());
  ASSERT_EQ(out.deliver.size(), 1u);
  EXPECT_EQ(out.deliver[0], update(3, 11, 12));
  EXPECT_EQ(gateway.stats().acks_sent, 0u);
  EXPECT_EQ(gateway.stats().beacons_sent, 0u);
}

TEST(RandomAccessGateway, SlottedAlohaDeliversWithoutAck) {
  RandomAccessGateway gateway(slotted_aloha_gateway_config(3));
  MacActions out;
  gateway.handle_frame(5, data_frame(1, 4, 4), out);
  EXPECT_TRUE(out.transmit.empty());
  ASSERT_EQ(out.deliver.size(), 1u);
  EXPECT_EQ(out.deliver[0], update(1, 4, 4));
}

TEST(RandomAccessGateway, AdraAcknowledgesEveryDataFrame) {
  RandomAccessGateway gateway(adra_gateway_config(3));
  MacActions out;
  gateway.start(0, out);  // beacon: sequence 0
  out.clear();
  gateway.handle_frame(13 * kMillisecond, data_frame(2, 41, 77), out);
  ASSERT_EQ(out.deliver.size(), 1u);
  EXPECT_EQ(out.deliver[0], update(2, 41, 77));
  ASSERT_EQ(out.transmit.size(), 1u);
  const Frame& ack = out.transmit[0];
  EXPECT_EQ(ack.header.sequence, 1);
  EXPECT_EQ(ack.header.source, gateway_address);
  EXPECT_EQ(ack.header.destination, node_address(2));
  EXPECT_EQ(std::get<Ack>(ack.payload), (Ack{2, 77, 41}));
  EXPECT_EQ(frame_problem(ack), std::nullopt);
  EXPECT_NO_THROW((void)encode(ack));
  out.clear();
  gateway.handle_frame(14 * kMillisecond, data_frame(2, 41, 77), out);  // a duplicate
  EXPECT_EQ(out.deliver.size(), 1u);
  ASSERT_EQ(out.transmit.size(), 1u);
  EXPECT_EQ(out.transmit[0].header.sequence, 2);
  EXPECT_EQ(gateway.stats().acks_sent, 2u);
}

TEST(RandomAccessGateway, IgnoresFramesNotForItAndRejectsUnknownSources) {
  RandomAccessGateway gateway(adra_gateway_config(3));
  MacActions out;
  gateway.handle_frame(0, data_frame(2, 1, 1, node_address(2), node_address(3)), out);
  gateway.handle_frame(0, data_frame(2, 1, 1, node_address(2), broadcast_address), out);
  gateway.handle_frame(0, data_frame(no_loop, 1, 1, node_address(1)), out);  // rejected
  gateway.handle_frame(0, data_frame(4, 1, 1), out);                         // rejected: N = 3
  // Rejected: the source is not the loop's node.
  gateway.handle_frame(0, data_frame(2, 1, 1, node_address(1)), out);
  gateway.handle_frame(0, testing::beacon_frame(0, gateway_address, gateway_address), out);
  gateway.handle_frame(0, testing::ack_frame(1, 1, 1, gateway_address), out);
  gateway.handle_frame(0, Frame{MacHeader{0, node_address(1), gateway_address}, Poll{1}}, out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(gateway.stats().frames_received, 8u);
  EXPECT_EQ(gateway.stats().frames_ignored, 5u);
  EXPECT_EQ(gateway.stats().frames_rejected, 3u);
  EXPECT_EQ(gateway.data_received_total(), 0u);
}

TEST(RandomAccessGateway, CountsDataPerLoop) {
  RandomAccessGateway gateway(slotted_aloha_gateway_config(3));
  MacActions out;
  const LoopId loops[] = {1, 3, 3, 2, 3};
  for (const LoopId loop : loops) gateway.handle_frame(0, data_frame(loop, 0, 0), out);
  EXPECT_EQ(out.deliver.size(), 5u);
  EXPECT_EQ(gateway.data_received(1), 1u);
  EXPECT_EQ(gateway.data_received(2), 1u);
  EXPECT_EQ(gateway.data_received(3), 3u);
  EXPECT_EQ(gateway.data_received(4), 0u);
  EXPECT_EQ(gateway.data_received(no_loop), 0u);
  EXPECT_EQ(gateway.data_received_total(), 5u);
}

TEST(RandomAccessGateway, RejectsABadConfigAndASecondStart) {
  std::vector<RandomAccessGatewayConfig> bad(7, adra_gateway_config(3));
  bad[0] = RandomAccessGatewayConfig{};  // loop_count not given
  bad[1].loop_count = broadcast_address;
  bad[2].frame_length_slots = 0;
  bad[3].frame_length_slots = 1025;
  bad[4].slot_duration = 0;
  bad[5].slot_duration = 1'500;           // not a whole number of µs
  bad[6].slot_duration = 5000 * kSecond;  // more µs than the beacon's 32 bits hold
  for (std::size_t k = 0; k < bad.size(); ++k) {
    EXPECT_THROW(RandomAccessGateway{bad[k]}, std::invalid_argument) << "case " << k;
  }
  EXPECT_NO_THROW(RandomAccessGateway{adra_gateway_config(3)});
  RandomAccessGateway gateway(adra_gateway_config(3));
  MacActions out;
  gateway.start(0, out);
  EXPECT_THROW(gateway.start(1, out), std::logic_error);
}

}  // namespace
}  // namespace ncsmac::mac
