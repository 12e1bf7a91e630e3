// VirtualAir without sockets: time is driven by hand. Unless a test says otherwise: two scalar
// loops, the medium's defaults (250 kbit/s, 192 µs preamble and turnaround, 6 dB capture, no
// loss, every link at -60 dBm), frames of 1 ms given by the caller.
#include "ncsmac/testbed/virtual_air.hpp"

#include <gtest/gtest.h>

#include "ncsmac/control/loop_catalogue.hpp"

namespace ncsmac::testbed {
namespace {

constexpr DurationNs kAirtime = kMillisecond;

TestbedSetup two_loops() {
  TestbedSetup setup;
  for (int k = 0; k < 2; ++k) {
    const LoopClass easy = builtin_loop_class("easy");
    setup.loops.push_back(TestbedLoop{"easy", easy.system, design_lqr(easy.system), std::nullopt});
  }
  return setup;
}

mac::Frame data_from(mac::LoopId loop) {
  mac::Data data;
  data.loop_id = loop;
  data.state = {1.0};
  return mac::Frame{mac::MacHeader{0, mac::node_address(loop), mac::gateway_address}, data};
}

mac::Frame beacon(std::uint32_t slot_us) {
  mac::Beacon b;
  b.frame_length_slots = 20;
  b.slot_duration_us = slot_us;
  return mac::Frame{mac::MacHeader{0, mac::gateway_address, mac::broadcast_address}, b};
}

// The records of every frame that ended by `now`.
std::vector<AirFrameRecord> records_until(VirtualAir& air, TimeNs now) {
  std::vector<AirDelivery> out;
  std::vector<AirFrameRecord> records;
  air.finish(now, out, &records);
  return records;
}

TEST(VirtualAir, AFrameReachesItsDestinationAtItsEndOnly) {
  VirtualAir air(two_loops());
  air.begin(1000, 1, kAirtime, 0, data_from(1));
  ASSERT_EQ(air.next_end(), 1000 + kAirtime);
  std::vector<AirDelivery> out;
  air.finish(1000 + kAirtime - 1, out);
  EXPECT_TRUE(out.empty());
  air.finish(1000 + kAirtime, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].receiver, 0);
  EXPECT_EQ(out[0].airtime, kAirtime);
  EXPECT_EQ(out[0].frame, data_from(1));
  EXPECT_EQ(air.loop_counters(1).transmissions, 1u);
  EXPECT_EQ(air.loop_counters(1).deliveries, 1u);
  EXPECT_FALSE(air.next_end().has_value());
}

TEST(VirtualAir, OverlappingEqualPowerFramesCollide) {
  VirtualAir air(two_loops());
  air.begin(0, 1, kAirtime, 0, data_from(1));
  air.begin(500 * kMicrosecond, 2, kAirtime, 0, data_from(2));  // after the first's preamble
  std::vector<AirDelivery> out;
  air.finish(2 * kMillisecond, out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(air.loop_counters(1).collisions, 1u);
  EXPECT_EQ(air.loop_counters(2).collisions, 1u);
  EXPECT_EQ(air.transmissions(), 2u);
}

TEST(VirtualAir, ABeaconReachesEveryNodeButNotItsSender) {
  VirtualAir air(two_loops());
  air.begin(0, 0, kAirtime, 0, beacon(10'000));
  std::vector<AirDelivery> out;
  air.finish(kAirtime, out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].receiver, 1);
  EXPECT_EQ(out[1].receiver, 2);
}

TEST(VirtualAir, ASecondFrameOfOneSenderWaitsForItsFirstOnTheAir) {
  VirtualAir air(two_loops());
  air.begin(0, 1, kAirtime, 0, data_from(1));
  air.begin(kAirtime / 2, 1, kAirtime, 0, data_from(1));  // its datagram overtook the first's end
  EXPECT_EQ(air.clamped_starts(), 1u);
  std::vector<AirDelivery> out;
  air.finish(2 * kAirtime, out);
  EXPECT_EQ(out.size(), 2u);
}

// The grid of the last beacon starts at its end (where nodes synchronise) and has the
// beacon's slots; the radio's deliberate delay is not an error.
TEST(VirtualAir, SlotStartErrorIsAgainstTheLastBeaconsGrid) {
  VirtualAir air(two_loops());
  air.begin(0, 0, kAirtime, 0, beacon(10'000));
  std::vector<AirDelivery> out;
  air.finish(kAirtime, out);
  // Slot 2 of the grid starts at 1 ms + 20 ms; sent 300 µs late, 200 µs of them on purpose.
  air.begin(21 * kMillisecond + 300 * kMicrosecond, 1, kAirtime, 200 * kMicrosecond, data_from(1));
  // 40 µs before slot 4's start.
  air.begin(41 * kMillisecond - 40 * kMicrosecond, 2, kAirtime, 0, data_from(2));
  const std::vector<std::int64_t>& errors = air.slot_start_errors().samples();
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_EQ(errors[0], 100 * kMicrosecond);
  EXPECT_EQ(errors[1], 40 * kMicrosecond);
}

TEST(VirtualAir, NoSlotStartErrorWithoutABeacon) {
  VirtualAir air(two_loops());
  air.begin(0, 1, kAirtime, 0, data_from(1));
  EXPECT_EQ(air.slot_start_errors().size(), 0u);
}

TEST(VirtualAir, ADeliveredFrameIsRecordedWithItsStartAndReceiver) {
  VirtualAir air(two_loops());
  air.begin(1000, 1, kAirtime, 0, data_from(1));
  const std::vector<AirFrameRecord> records = records_until(air, 1000 + kAirtime);
  ASSERT_EQ(records.size(), 1u);
  EXPECT_EQ(records[0].start, 1000);
  EXPECT_EQ(records[0].airtime, kAirtime);
  EXPECT_EQ(records[0].sender, 1);
  EXPECT_EQ(records[0].outcome, AirOutcome::delivered);
  EXPECT_EQ(records[0].receivers, std::vector<std::uint16_t>{0});
  EXPECT_EQ(records[0].frame, data_from(1));
  EXPECT_EQ(air.frame_count(mac::FrameType::data, AirOutcome::delivered), 1u);
  EXPECT_EQ(air.frame_count(mac::FrameType::data, AirOutcome::collided), 0u);
}

TEST(VirtualAir, CollidedFramesAreCountedByTypeAndOutcome) {
  VirtualAir air(two_loops());
  air.begin(0, 1, kAirtime, 0, data_from(1));
  air.begin(500 * kMicrosecond, 2, kAirtime, 0, data_from(2));
  const std::vector<AirFrameRecord> records = records_until(air, 2 * kMillisecond);
  ASSERT_EQ(records.size(), 2u);
  for (const AirFrameRecord& record : records) {
    EXPECT_EQ(record.outcome, AirOutcome::collided);
    EXPECT_TRUE(record.receivers.empty());
  }
  EXPECT_EQ(air.frame_count(mac::FrameType::data, AirOutcome::collided), 2u);
}

// Node 1 ends a frame 100 µs before the beacon starts, inside its 192 µs turnaround: it
// cannot hear the beacon, node 2 can.
TEST(VirtualAir, ABeaconSomeNodesMissIsPartlyDelivered) {
  VirtualAir air(two_loops());
  air.begin(0, 1, kAirtime, 0, data_from(1));
  air.begin(kAirtime + 100 * kMicrosecond, 0, kAirtime, 0, beacon(10'000));
  const std::vector<AirFrameRecord> records = records_until(air, 3 * kMillisecond);
  ASSERT_EQ(records.size(), 2u);
  EXPECT_EQ(records[0].outcome, AirOutcome::delivered);
  EXPECT_EQ(records[1].outcome, AirOutcome::partly_delivered);
  EXPECT_EQ(records[1].receivers, std::vector<std::uint16_t>{2});
  EXPECT_EQ(air.frame_count(mac::FrameType::beacon, AirOutcome::partly_delivered), 1u);
}

// The gateway's beacon overlaps node 1's data frame: the gateway cannot receive while it
// sends, node 1 cannot hear the beacon while it sends, and at node 2 the two equal-power
// frames collide. No intended receiver decodes either; each is named by the lowest-numbered
// intended receiver's reason: half-duplex (the gateway; node 1).
TEST(VirtualAir, AFrameNobodyDecodesIsNamedByItsFirstReceiversReason) {
  VirtualAir air(two_loops());
  air.begin(0, 1, kAirtime, 0, data_from(1));
  air.begin(100 * kMicrosecond, 0, kAirtime, 0, beacon(10'000));
  const std::vector<AirFrameRecord> records = records_until(air, 3 * kMillisecond);
  ASSERT_EQ(records.size(), 2u);
  EXPECT_EQ(records[0].outcome, AirOutcome::half_duplex);
  EXPECT_EQ(records[1].outcome, AirOutcome::half_duplex);
  EXPECT_TRUE(records[0].receivers.empty());
  EXPECT_TRUE(records[1].receivers.empty());
}

// Timed transmissions, µs on the air's clock (B beacon, 1 and 2 the nodes' data frames):
//
//   heard at      0      200         1300
//   wanted start  1000 (B)  1100 (1)   1200 (2, late: begins at 1300)
//   on the air    |1000 B=========2000|
//                       |1100 1=========2100|
//                               |1300 2=========2300|
//
// Each frame heard before its start begins exactly at it; the late one begins when it is
// heard, and only it counts as late, by 100 µs.
TEST(VirtualAir, TimedFramesBeginAtTheirStartAndLateOnesOnArrival) {
  VirtualAir air(two_loops());
  std::vector<AirDelivery> out;
  std::vector<AirFrameRecord> records;
  air.hear(0, 1000 * kMicrosecond, 0, kAirtime, 0, beacon(10'000));
  air.hear(200 * kMicrosecond, 1100 * kMicrosecond, 1, kAirtime, 0, data_from(1));
  EXPECT_EQ(air.next_event(), 1000 * kMicrosecond);
  air.advance(999 * kMicrosecond, out, &records);
  EXPECT_EQ(air.transmissions(), 0u);
  air.advance(1250 * kMicrosecond, out, &records);
  EXPECT_EQ(air.transmissions(), 2u);
  EXPECT_EQ(air.next_event(), 2000 * kMicrosecond);  // the beacon's end
  air.hear(1300 * kMicrosecond, 1200 * kMicrosecond, 2, kAirtime, 0, data_from(2));
  EXPECT_EQ(air.next_event(), 1300 * kMicrosecond);
  air.advance(3 * kMillisecond, out, &records);
  ASSERT_EQ(records.size(), 3u);
  EXPECT_EQ(records[0].start, 1000 * kMicrosecond);
  EXPECT_EQ(records[1].start, 1100 * kMicrosecond);
  EXPECT_EQ(records[2].start, 1300 * kMicrosecond);
  EXPECT_EQ(air.late_starts(), 1u);
  EXPECT_EQ(air.start_lateness().samples(),
            (std::vector<std::int64_t>{0, 0, 100 * kMicrosecond}));
  // Every delivery carries its frame's end on the air.
  for (const AirDelivery& delivery : out) {
    EXPECT_TRUE(delivery.end == 2000 * kMicrosecond || delivery.end == 2100 * kMicrosecond ||
                delivery.end == 2300 * kMicrosecond);
  }
}

// The air woke late (at 5 ms) for frames due long before: it replays them in time order, so
// node 2's frame, wanted at 2.5 ms, starts after node 1's ended at 2 ms and both arrive whole,
// as they would have had the air kept time; the second of two frames heard out of order of
// their starts still begins second.
TEST(VirtualAir, ALateWakeupReplaysStartsAndEndsInTimeOrder) {
  VirtualAir air(two_loops());
  air.hear(0, 2500 * kMicrosecond, 2, kAirtime, 0, data_from(2));
  air.hear(10 * kMicrosecond, 1000 * kMicrosecond, 1, kAirtime, 0, data_from(1));
  EXPECT_EQ(air.next_event(), 1000 * kMicrosecond);
  std::vector<AirDelivery> out;
  std::vector<AirFrameRecord> records;
  air.advance(5 * kMillisecond, out, &records);
  ASSERT_EQ(records.size(), 2u);
  EXPECT_EQ(records[0].sender, 1);
  EXPECT_EQ(records[0].start, 1000 * kMicrosecond);
  EXPECT_EQ(records[1].sender, 2);
  EXPECT_EQ(records[1].start, 2500 * kMicrosecond);
  EXPECT_EQ(records[0].outcome, AirOutcome::delivered);
  EXPECT_EQ(records[1].outcome, AirOutcome::delivered);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].end, 2000 * kMicrosecond);
  EXPECT_EQ(out[1].end, 3500 * kMicrosecond);
  EXPECT_EQ(air.late_starts(), 0u);
  EXPECT_FALSE(air.next_event().has_value());
}

// A data frame timed at its slot start less nothing: the slot-start error is 0 when the node's
// grid is the beacon's end, and the processing delay its radio added is taken off.
TEST(VirtualAir, ATimedFrameOnTheBeaconGridHasNoSlotStartError) {
  VirtualAir air(two_loops());
  std::vector<AirDelivery> out;
  air.hear(0, 0, 0, kAirtime, 0, beacon(10'000));
  air.advance(kAirtime, out);
  // Slot 2 of the grid starts at 1 ms + 20 ms; the radio added 700 µs on purpose.
  const TimeNs slot_start = kAirtime + 20 * kMillisecond;
  air.hear(slot_start, slot_start + 700 * kMicrosecond, 1, kAirtime, 700 * kMicrosecond,
           data_from(1));
  air.advance(slot_start + 2 * kMillisecond, out);
  EXPECT_EQ(air.slot_start_errors().samples(), std::vector<std::int64_t>{0});
}

TEST(VirtualAir, OutcomeNames) {
  EXPECT_STREQ(name(AirOutcome::delivered), "delivered");
  EXPECT_STREQ(name(AirOutcome::partly_delivered), "partly_delivered");
  EXPECT_STREQ(name(AirOutcome::collided), "collided");
  EXPECT_STREQ(name(AirOutcome::link_loss), "link_loss");
  EXPECT_STREQ(name(AirOutcome::half_duplex), "half_duplex");
}

}  // namespace
}  // namespace ncsmac::testbed
