// SlotStartTimer: the slot starts a slotted random-access node acts on, each at most once, and
// a frame's first slot only after that frame's beacon (frames of 20 slots of 10 ms).
//
//   time (ms)    0     10   ...  200            210   ...  400  401        411
//   GW           B(0)             B(20) lost                B(40), late
//   node         |0    |1        (20 waits)      |21        (40 waits) |40  |41
//                                 no beacon by 210: slot 20 passes     acts at its beacon
#include "ncsmac/mac/slot_start_timer.hpp"

#include <gtest/gtest.h>

#include "random_access_test_support.hpp"

namespace ncsmac::mac {
namespace {

using testing::beacon_frame;
using testing::slot_ns;

TEST(SlotStartTimer, NothingBeforeTheFirstBeacon) {
  SlotStartTimer timer;
  EXPECT_FALSE(timer.synchronised());
  EXPECT_EQ(timer.next_wakeup(), std::nullopt);
  EXPECT_EQ(timer.take_slot(0), std::nullopt);
  EXPECT_EQ(timer.take_slot(50 * kMillisecond), std::nullopt);
}

TEST(SlotStartTimer, IgnoresFramesThatAreNoBeaconOfTheGatewayToEveryone) {
  SlotStartTimer timer;
  EXPECT_FALSE(timer.on_frame(0, beacon_frame(0, gateway_address, node_address(3))));
  EXPECT_FALSE(timer.on_frame(0, beacon_frame(0, node_address(2))));
  Frame no_duration = beacon_frame(0);
  std::get<Beacon>(no_duration.payload).slot_duration_us = 0;
  EXPECT_FALSE(timer.on_frame(0, no_duration));
  EXPECT_FALSE(timer.on_frame(0, Frame{MacHeader{0, gateway_address, broadcast_address}, Poll{1}}));
  EXPECT_FALSE(timer.synchronised());
  EXPECT_EQ(timer.next_wakeup(), std::nullopt);
}

// A beacon for slot 40 at 5 ms: slot 40 starts at 5 ms, slot 41 at 15 ms, ...
TEST(SlotStartTimer, HandsOutEverySlotStartOnce) {
  SlotStartTimer timer;
  EXPECT_TRUE(timer.on_frame(5 * kMillisecond, beacon_frame(40)));
  EXPECT_EQ(timer.next_wakeup(), 5 * kMillisecond);  // the beacon's own slot, at once
  EXPECT_EQ(timer.take_slot(5 * kMillisecond), 40u);
  EXPECT_EQ(timer.next_wakeup(), 15 * kMillisecond);
  EXPECT_EQ(timer.take_slot(5 * kMillisecond), std::nullopt);  // no second time
  EXPECT_EQ(timer.take_slot(15 * kMillisecond - 1), std::nullopt);
  EXPECT_EQ(timer.take_slot(15 * kMillisecond), 41u);
  EXPECT_EQ(timer.next_wakeup(), 25 * kMillisecond);
  EXPECT_EQ(timer.slots_skipped(), 0u);
}

// A node that is not woken at every slot start passes the slots that started before its call:
// a slot starting at the call's own instant is left to it; none of them counts as skipped.
TEST(SlotStartTimer, PassesTheSlotsThatStartedBeforeACall) {
  SlotStartTimer timer;
  EXPECT_EQ(timer.pass_slots_started_before(50 * kMillisecond), 0u);  // not synchronised
  timer.on_frame(0, beacon_frame(0));
  EXPECT_EQ(timer.pass_slots_started_before(0), 0u);  // slot 0 starts now
  EXPECT_EQ(timer.pass_slots_started_before(1), 1u);
  EXPECT_EQ(timer.next_slot(), 1u);
  EXPECT_EQ(timer.pass_slots_started_before(20 * kMillisecond), 1u);  // slot 1; slot 2 starts now
  EXPECT_EQ(timer.pass_slots_started_before(20 * kMillisecond + 1), 1u);
  EXPECT_EQ(timer.pass_slots_started_before(50 * kMillisecond + 1), 3u);  // slots 3, 4, 5
  // Slot 100, a frame's first, has not begun while it waits for its beacon (until 1010 ms).
  EXPECT_EQ(timer.pass_slots_started_before(1005 * kMillisecond), 94u);  // 6..99
  EXPECT_EQ(timer.next_slot(), 100u);
  EXPECT_EQ(timer.next_wakeup(), 1010 * kMillisecond);
  EXPECT_EQ(timer.pass_slots_started_before(1010 * kMillisecond), 0u);
  EXPECT_EQ(timer.pass_slots_started_before(1050 * kMillisecond), 5u);  // 100..104
  EXPECT_EQ(timer.next_wakeup(), 1050 * kMillisecond);
  EXPECT_EQ(timer.take_slot(1050 * kMillisecond), 105u);
  EXPECT_EQ(timer.pass_slots_before(110), 4u);
  EXPECT_EQ(timer.pass_slots_before(109), 0u);  // not backwards
  EXPECT_EQ(timer.next_wakeup(), 1100 * kMillisecond);
  // Many slots at once, up to one that waits for its beacon (slot 200, contains 2005 ms).
  EXPECT_EQ(timer.pass_slots_started_before(2005 * kMillisecond), 90u);  // 110..199
  EXPECT_EQ(timer.next_wakeup(), 2010 * kMillisecond);
  EXPECT_EQ(timer.slots_skipped(), 0u);
  EXPECT_EQ(timer.slots_without_beacon(), 0u);  // passed, not woken for
}

TEST(SlotStartTimer, ALateWakeupActsOnTheCurrentSlotAndCountsTheSkippedOnes) {
  SlotStartTimer timer;
  timer.on_frame(0, beacon_frame(0));
  EXPECT_EQ(timer.take_slot(0), 0u);
  EXPECT_EQ(timer.take_slot(35 * kMillisecond), 3u);  // slots 1 and 2 passed unseen
  EXPECT_EQ(timer.slots_skipped(), 2u);
  EXPECT_EQ(timer.next_wakeup(), 40 * kMillisecond);
}

// A late wakeup that finds a frame's first slot awaiting its beacon hands out nothing; a later
// one counts that slot as without beacon and the others as skipped.
TEST(SlotStartTimer, ALateWakeupNeverActsInAFramesFirstSlotBeforeItsBeacon) {
  SlotStartTimer timer;
  timer.on_frame(0, beacon_frame(0));
  EXPECT_EQ(timer.take_slot(0), 0u);
  EXPECT_EQ(timer.take_slot(205 * kMillisecond), std::nullopt);  // in slot 20
  EXPECT_EQ(timer.next_slot(), 20u);
  EXPECT_EQ(timer.next_wakeup(), 210 * kMillisecond);
  EXPECT_EQ(timer.slots_skipped(), 19u);  // 1..19
  EXPECT_EQ(timer.take_slot(255 * kMillisecond), 25u);
  EXPECT_EQ(timer.slots_without_beacon(), 1u);  // 20
  EXPECT_EQ(timer.slots_skipped(), 23u);         // and 21..24
}

// The timeline at the top: the beacon of slot 20 lost, the one of slot 40 1 ms late.
TEST(SlotStartTimer, AFramesFirstSlotWaitsForItsBeaconUntilTheNextSlot) {
  SlotStartTimer timer;
  timer.on_frame(0, beacon_frame(0));
  for (std::uint64_t slot = 0; slot < 20; ++slot) {
    const TimeNs start = static_cast<TimeNs>(slot) * slot_ns;
    ASSERT_EQ(timer.next_wakeup(), start);
    ASSERT_EQ(timer.take_slot(start), slot);
  }
  EXPECT_EQ(timer.next_wakeup(), 210 * kMillisecond);  // slot 20 waits for its beacon
  EXPECT_EQ(timer.take_slot(200 * kMillisecond), std::nullopt);
  EXPECT_EQ(timer.take_slot(210 * kMillisecond), 21u);  // it did not come: the count goes on
  EXPECT_EQ(timer.slots_without_beacon(), 1u);
  for (std::uint64_t slot = 22; slot < 40; ++slot) {
    ASSERT_EQ(timer.take_slot(static_cast<TimeNs>(slot) * slot_ns), slot);
  }
  EXPECT_EQ(timer.take_slot(400 * kMillisecond), std::nullopt);
  EXPECT_TRUE(timer.on_frame(401 * kMillisecond, beacon_frame(40)));
  EXPECT_EQ(timer.next_wakeup(), 401 * kMillisecond);  // slot 40 at its beacon
  EXPECT_EQ(timer.take_slot(401 * kMillisecond), 40u);
  EXPECT_EQ(timer.next_wakeup(), 411 * kMillisecond);
  EXPECT_EQ(timer.slots_skipped(), 0u);
  EXPECT_EQ(timer.slots_without_beacon(), 1u);
}

// The beacon of slot 20 comes after the node gave up on slot 20 and acted on slot 21: the grid
// moves, and no slot is handed out twice.
TEST(SlotStartTimer, ABeaconAfterTheNextSlotStartedNeverRepeatsASlot) {
  SlotStartTimer timer;
  timer.on_frame(0, beacon_frame(0));
  for (std::uint64_t slot = 0; slot < 20; ++slot) {
    ASSERT_EQ(timer.take_slot(static_cast<TimeNs>(slot) * slot_ns), slot);
  }
  EXPECT_EQ(timer.take_slot(210 * kMillisecond), 21u);
  EXPECT_TRUE(timer.on_frame(212 * kMillisecond, beacon_frame(20)));
  EXPECT_EQ(timer.clock().slot_start(20), 212 * kMillisecond);
  EXPECT_EQ(timer.next_wakeup(), 232 * kMillisecond);  // slot 22 on the new grid
  EXPECT_EQ(timer.take_slot(212 * kMillisecond), std::nullopt);
  EXPECT_EQ(timer.take_slot(232 * kMillisecond), 22u);
}

// The beacon of slot 20 comes 1 ms before the node's count reaches slot 20.
TEST(SlotStartTimer, AnEarlyBeaconStartsItsSlotAtOnce) {
  SlotStartTimer timer;
  timer.on_frame(0, beacon_frame(0));
  for (std::uint64_t slot = 0; slot < 20; ++slot) {
    ASSERT_EQ(timer.take_slot(static_cast<TimeNs>(slot) * slot_ns), slot);
  }
  EXPECT_EQ(timer.next_wakeup(), 210 * kMillisecond);
  timer.on_frame(199 * kMillisecond, beacon_frame(20));
  EXPECT_EQ(timer.next_wakeup(), 199 * kMillisecond);
  EXPECT_EQ(timer.take_slot(199 * kMillisecond), 20u);
  EXPECT_EQ(timer.next_wakeup(), 209 * kMillisecond);
}

// One slot per frame: every slot is a frame's first and is acted on at its beacon only.
TEST(SlotStartTimer, WithOneSlotPerFrameActsOnlyAtBeacons) {
  SlotStartTimer timer;
  Frame beacon = beacon_frame(0);
  std::get<Beacon>(beacon.payload).frame_length_slots = 1;
  timer.on_frame(0, beacon);
  EXPECT_EQ(timer.take_slot(0), 0u);
  EXPECT_EQ(timer.next_wakeup(), 20 * kMillisecond);  // slot 1 waits until slot 2 starts
  EXPECT_EQ(timer.take_slot(20 * kMillisecond), std::nullopt);  // slot 2 waits too
  EXPECT_EQ(timer.next_slot(), 2u);
  EXPECT_EQ(timer.slots_without_beacon(), 1u);
  std::get<Beacon>(beacon.payload).slot_index = 2;
  timer.on_frame(22 * kMillisecond, beacon);
  EXPECT_EQ(timer.take_slot(22 * kMillisecond), 2u);
}

}  // namespace
}  // namespace ncsmac::mac
