// SlotClock: the slot grid a node learns from beacons, counting on through lost beacons.
//
//   time (ms)   0    10   20   30  ...  200  210
//   GW          B(slot 40, 10 ms, 20 slots)   B(slot 60) lost    B(slot 80) at 401 ms
//   node grid   |40  |41  |42  |43 ...  |60  |61 ...               |80 (re-synchronised)
#include "ncsmac/mac/slot_clock.hpp"

#include <gtest/gtest.h>

namespace ncsmac::mac {
namespace {

Beacon beacon(std::uint64_t slot_index, Schedule schedule = {}) {
  Beacon b;
  b.frame_length_slots = 20;
  b.slot_duration_us = 10'000;
  b.slot_index = slot_index;
  b.schedule = schedule;
  return b;
}

TEST(SlotClock, UnsynchronisedUntilTheFirstBeacon) {
  SlotClock clock;
  EXPECT_FALSE(clock.synchronised());
  EXPECT_EQ(clock.slot_at(5 * kMillisecond), std::nullopt);
  EXPECT_EQ(clock.next_slot(5 * kMillisecond), std::nullopt);
  EXPECT_THROW((void)clock.slot_start(1), std::logic_error);
}

TEST(SlotClock, CountsSlotsFromTheBeaconAndThroughALostOne) {
  SlotClock clock;
  clock.on_beacon(0, beacon(40));
  EXPECT_TRUE(clock.synchronised());
  EXPECT_EQ(clock.slot_duration(), 10 * kMillisecond);
  EXPECT_EQ(clock.slot_at(0), 40u);
  EXPECT_EQ(clock.slot_at(9'999'999), 40u);
  EXPECT_EQ(clock.slot_at(10 * kMillisecond), 41u);
  // The beacon of slot 60 (at 200 ms) is lost: the node keeps counting.
  EXPECT_EQ(clock.slot_at(205 * kMillisecond), 60u);
  EXPECT_EQ(clock.slot_start(61), 210 * kMillisecond);
  EXPECT_EQ(clock.next_slot(200 * kMillisecond), 60u);
  EXPECT_EQ(clock.next_slot(200 * kMillisecond + 1), 61u);
}

TEST(SlotClock, ResynchronisesOnTheNextBeacon) {
  SlotClock clock;
  clock.on_beacon(0, beacon(40));
  clock.on_beacon(401 * kMillisecond, beacon(80));  // 1 ms later than the old grid says
  EXPECT_EQ(clock.slot_start(80), 401 * kMillisecond);
  EXPECT_EQ(clock.slot_at(400 * kMillisecond + 500'000), std::nullopt);
  EXPECT_EQ(clock.slot_at(411 * kMillisecond), 81u);
}

// Frames of 20 slots from a beacon of slot 40: slots 60, 80, ... are frames' first slots that
// wait for their own beacon; slot 40 has its beacon, the others are inside frames.
TEST(SlotClock, FramesFirstSlotsAfterTheLastBeaconAwaitTheirBeacon) {
  SlotClock clock;
  EXPECT_FALSE(clock.awaits_beacon(20));  // no beacon yet
  clock.on_beacon(0, beacon(40));
  EXPECT_FALSE(clock.awaits_beacon(40));
  EXPECT_FALSE(clock.awaits_beacon(20));  // before the beacon's frame
  EXPECT_FALSE(clock.awaits_beacon(59));
  EXPECT_TRUE(clock.awaits_beacon(60));
  EXPECT_FALSE(clock.awaits_beacon(61));
  EXPECT_TRUE(clock.awaits_beacon(80));
  EXPECT_EQ(clock.count_awaiting_beacon(40, 60), 0u);
  EXPECT_EQ(clock.count_awaiting_beacon(40, 61), 1u);
  EXPECT_EQ(clock.count_awaiting_beacon(60, 61), 1u);
  EXPECT_EQ(clock.count_awaiting_beacon(61, 80), 0u);
  EXPECT_EQ(clock.count_awaiting_beacon(0, 101), 3u);  // 60, 80, 100
  EXPECT_EQ(clock.count_awaiting_beacon(90, 80), 0u);
  clock.on_beacon(600 * kMillisecond, beacon(60));  // the beacon of slot 60 arrives
  EXPECT_FALSE(clock.awaits_beacon(60));
  EXPECT_TRUE(clock.awaits_beacon(80));
}

TEST(SlotClock, ScheduleOfTheLastBeaconsFrame) {
  SlotClock clock;
  Schedule schedule(20, no_loop);
  schedule[0] = 3;
  schedule[19] = 7;
  clock.on_beacon(0, beacon(40, schedule));
  EXPECT_EQ(clock.scheduled_loop(40), 3);
  EXPECT_EQ(clock.scheduled_loop(41), no_loop);
  EXPECT_EQ(clock.scheduled_loop(59), 7);
  EXPECT_EQ(clock.scheduled_loop(60), std::nullopt);  // next frame: its beacon is not known
  EXPECT_EQ(clock.scheduled_loop(39), std::nullopt);
  clock.on_beacon(200 * kMillisecond, beacon(60));  // a beacon without schedule
  EXPECT_EQ(clock.scheduled_loop(60), std::nullopt);
}

}  // namespace
}  // namespace ncsmac::mac
