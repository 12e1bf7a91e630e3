// SlotStartTimer: the slot starts a slotted random-access node acts on, each at most once.
//
//   time (ms)    0     10    20   ...  200         399/400/401        410/411
//   GW           B(0)             ...  B(20) lost  B(40), early/late
//   node         |0    |1    |2   ...  |20 counted |40 once            |41
//                                                  (a beacon for a slot already taken moves
//                                                   the grid, never repeats the slot)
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
  EXPECT_EQ(timer.pass_slots_started_before(1000 * kMillisecond), 94u);  // 6..99
  EXPECT_EQ(timer.next_slot(), 100u);
  EXPECT_EQ(timer.next_wakeup(), 1000 * kMillisecond);
  EXPECT_EQ(timer.take_slot(1000 * kMillisecond), 100u);
  EXPECT_EQ(timer.pass_slots_before(105), 4u);
  EXPECT_EQ(timer.pass_slots_before(104), 0u);  // not backwards
  EXPECT_EQ(timer.next_wakeup(), 1050 * kMillisecond);
  EXPECT_EQ(timer.slots_skipped(), 0u);
}

TEST(SlotStartTimer, ALateWakeupActsOnTheCurrentSlotAndCountsTheSkippedOnes) {
  SlotStartTimer timer;
  timer.on_frame(0, beacon_frame(0));
  EXPECT_EQ(timer.take_slot(0), 0u);
  EXPECT_EQ(timer.take_slot(35 * kMillisecond), 3u);  // slots 1 and 2 passed unseen
  EXPECT_EQ(timer.slots_skipped(), 2u);
  EXPECT_EQ(timer.next_wakeup(), 40 * kMillisecond);
}

// Beacon of slot 20 lost: the count goes on; the beacon of slot 40 comes 1 ms after the node's
// own count reached slot 40, which the node already acted on.
TEST(SlotStartTimer, CountsThroughALostBeaconAndNeverRepeatsASlotOnResync) {
  SlotStartTimer timer;
  timer.on_frame(0, beacon_frame(0));
  for (std::uint64_t slot = 0; slot <= 40; ++slot) {
    const TimeNs start = static_cast<TimeNs>(slot) * slot_ns;
    ASSERT_EQ(timer.next_wakeup(), start);
    ASSERT_EQ(timer.take_slot(start), slot);
  }
  EXPECT_TRUE(timer.on_frame(401 * kMillisecond, beacon_frame(40)));
  EXPECT_EQ(timer.clock().slot_start(40), 401 * kMillisecond);
  EXPECT_EQ(timer.next_wakeup(), 411 * kMillisecond);  // slot 41 on the new grid
  EXPECT_EQ(timer.take_slot(401 * kMillisecond), std::nullopt);
  EXPECT_EQ(timer.take_slot(411 * kMillisecond), 41u);
}

// The beacon of slot 40 comes 1 ms before the node's count reaches slot 40.
TEST(SlotStartTimer, AnEarlyBeaconStartsItsSlotAtOnce) {
  SlotStartTimer timer;
  timer.on_frame(0, beacon_frame(0));
  for (std::uint64_t slot = 0; slot < 40; ++slot) {
    ASSERT_EQ(timer.take_slot(static_cast<TimeNs>(slot) * slot_ns), slot);
  }
  EXPECT_EQ(timer.next_wakeup(), 400 * kMillisecond);
  timer.on_frame(399 * kMillisecond, beacon_frame(40));
  EXPECT_EQ(timer.next_wakeup(), 399 * kMillisecond);
  EXPECT_EQ(timer.take_slot(399 * kMillisecond), 40u);
  EXPECT_EQ(timer.next_wakeup(), 409 * kMillisecond);
}

}  // namespace
}  // namespace ncsmac::mac
