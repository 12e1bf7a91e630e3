// SlottedAlohaNode: at each slot start learnt from beacons, a node holding an update sends it
// with probability p.
//
//   time (ms)   0         3     10        13     20   ...  200          210   ...  401
//   GW          B(slot 0)                                  B(20) lost              B(40), late
//   plant             u0              u1                    (every 10 ms, phase 3 ms)
//   node        |0 empty      |1 send u0       |2 send u1  (20 waits)    |21 send  |40 send
//   (p = 1 in the timeline; other tests vary p; a frame's first slot waits for its beacon,
//   and passes unused if the beacon has not come when the next slot starts)
//
// The node draws the coins of the coming slots as soon as it holds an update and sleeps until
// the slot whose coin succeeds; with an empty buffer it asks for no wakeup at all.
#include "ncsmac/mac/slotted_aloha_node.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

#include "random_access_test_support.hpp"

namespace ncsmac::mac {
namespace {

using testing::beacon_frame;
using testing::sent_data;
using testing::slot_ns;
using testing::update;

constexpr TimeNs phase_ns = 3 * kMillisecond;  // the plant samples 3 ms into each slot

SlottedAlohaNode make_node(double p, std::uint64_t seed = 1, LoopId loop = 2) {
  return SlottedAlohaNode(loop, SlottedAlohaNodeConfig{p, QueueDiscipline::lcfs},
                          RandomStream(seed, StreamPurpose::test, loop));
}

TimeNs slot_start(std::uint64_t slot) {
  return static_cast<TimeNs>(slot) * slot_ns;
}

// Drives one slot as a runtime would: at a frame's first slot after slot 0 (whose beacon the
// tests give themselves) the GW's beacon, unless `beacon_heard` is false; the slot start (the
// timer, if the node's wakeup is due; it is never one that passed), then the plant's update
// of step `slot` 3 ms later. Returns what the node sent at the slot start.
MacActions run_slot(SlottedAlohaNode& node, std::uint64_t slot, bool beacon_heard = true) {
  MacActions at_start;
  if (beacon_heard && slot > 0 && slot % 20 == 0) {
    node.handle_frame(slot_start(slot), beacon_frame(slot), at_start);
  }
  const std::optional<TimeNs> wake = node.next_wakeup();
  if (wake && *wake <= slot_start(slot)) {
    EXPECT_EQ(*wake, slot_start(slot));
    node.handle_timer(slot_start(slot), at_start);
  }
  MacActions at_update;
  const auto step = static_cast<Step>(slot);
  node.handle_update(slot_start(slot) + phase_ns,
                     update(node.loop(), step, static_cast<std::uint32_t>(slot)), at_update);
  EXPECT_TRUE(at_update.empty());  // updates wait for a slot start
  return at_start;
}

TEST(SlottedAlohaNode, NeverTransmitsBeforeTheFirstBeacon) {
  SlottedAlohaNode node = make_node(1.0);
  MacActions out;
  for (std::uint64_t k = 0; k < 5; ++k) {
    node.handle_update(slot_start(k) + phase_ns, update(2, static_cast<Step>(k), 0), out);
    node.handle_timer(slot_start(k + 1), out);
    EXPECT_EQ(node.next_wakeup(), std::nullopt);
  }
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(node.buffer().size(), 1u);  // the newest update waits (LCFS)
}

TEST(SlottedAlohaNode, TransmitsOnlyAtSlotStarts) {
  SlottedAlohaNode node = make_node(1.0);
  MacActions out;
  node.handle_frame(0, beacon_frame(0), out);
  EXPECT_EQ(node.next_wakeup(), std::nullopt);  // nothing to send: no wakeup
  node.handle_timer(0, out);  // slot 0: nothing to send yet
  EXPECT_TRUE(out.empty());
  node.handle_update(phase_ns, update(2, 0, 7), out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(node.next_wakeup(), 10 * kMillisecond);
  node.handle_timer(9 * kMillisecond, out);  // early: nothing
  EXPECT_TRUE(out.empty());
  node.handle_timer(10 * kMillisecond, out);
  ASSERT_EQ(out.transmit.size(), 1u);
  const Frame& frame = out.transmit[0];
  EXPECT_EQ(frame.header.sequence, 0);
  EXPECT_EQ(frame.header.source, node_address(2));
  EXPECT_EQ(frame.header.destination, gateway_address);
  EXPECT_EQ(std::get<Data>(frame.payload), update(2, 0, 7));
  EXPECT_TRUE(node.buffer().empty());  // no ACK: the sent update is gone
  EXPECT_EQ(node.next_wakeup(), std::nullopt);
  node.handle_update(13 * kMillisecond, update(2, 1, 8), out);
  EXPECT_EQ(node.next_wakeup(), 20 * kMillisecond);
}

TEST(SlottedAlohaNode, WithPOneTransmitsInEverySlotThatHasAnUpdate) {
  SlottedAlohaNode node = make_node(1.0);
  MacActions out;
  node.handle_frame(0, beacon_frame(0), out);
  EXPECT_TRUE(run_slot(node, 0).empty());  // slot 0 has no update yet
  for (std::uint64_t slot = 1; slot <= 50; ++slot) {
    const auto data = sent_data(run_slot(node, slot));
    ASSERT_EQ(data.size(), 1u) << "slot " << slot;
    EXPECT_EQ(data[0].generation_step, static_cast<Step>(slot - 1));
  }
  // The plant pauses for two slots: nothing to send in the second.
  MacActions pause;
  node.handle_timer(slot_start(51), pause);
  EXPECT_EQ(pause.transmit.size(), 1u);  // step 50
  pause.clear();
  node.handle_timer(slot_start(52), pause);
  EXPECT_TRUE(pause.empty());
  EXPECT_EQ(node.stats().data_frames_sent, 51u);
  EXPECT_EQ(node.slots_with_update(), 51u);
  EXPECT_EQ(node.slots_without_update(), 2u);
}

TEST(SlottedAlohaNode, WithPZeroNeverTransmits) {
  SlottedAlohaNode node = make_node(0.0);
  MacActions out;
  node.handle_frame(0, beacon_frame(0), out);
  for (std::uint64_t slot = 0; slot < 1000; ++slot) EXPECT_TRUE(run_slot(node, slot).empty());
  EXPECT_EQ(node.stats().data_frames_sent, 0u);
  // The update of slot 0 drew the coins of slots 1..kMaxCoinsAhead at once, all failed; the
  // node wakes after them to draw on.
  EXPECT_EQ(node.slots_with_update(), SlottedAlohaNode::kMaxCoinsAhead);
  EXPECT_EQ(node.next_wakeup(), slot_start(1 + SlottedAlohaNode::kMaxCoinsAhead));
  MacActions later;
  node.handle_timer(slot_start(1 + SlottedAlohaNode::kMaxCoinsAhead), later);
  EXPECT_TRUE(later.empty());
  EXPECT_EQ(node.slots_with_update(), 2 * SlottedAlohaNode::kMaxCoinsAhead + 1);
}

// Every slot but the first finds an update, so each of the n = 99 999 flips of slots
// 1..99 999 is a Bernoulli(p) trial (the node has drawn a few more, ahead, by the end); the
// transmit fraction has standard error sqrt(p (1 − p) / n) (≈ 0.0014 at p = 0.3), and a
// deviation beyond 5 of them has probability below 1e-6 for a correct coin.
TEST(SlottedAlohaNode, TransmitFractionMatchesPOverManySlots) {
  constexpr std::uint64_t slots = 100'000;
  for (const double p : {0.3, 1.0 / 15.0}) {
    SlottedAlohaNode node = make_node(p, 20261214);
    MacActions out;
    node.handle_frame(0, beacon_frame(0), out);
    std::uint64_t sent = 0;
    for (std::uint64_t slot = 0; slot < slots; ++slot) {
      sent += run_slot(node, slot).transmit.size();
    }
    const auto trials = static_cast<double>(slots - 1);
    EXPECT_GE(node.slots_with_update(), slots - 1);
    const double fraction = static_cast<double>(sent) / trials;
    const double standard_error = std::sqrt(p * (1.0 - p) / trials);
    EXPECT_NEAR(fraction, p, 5.0 * standard_error) << "p = " << p;
  }
}

// The timeline at the top: the beacon of slot 20 is lost, the one of slot 40 comes 1 ms after
// the node's own count reached slot 40. The node sends in neither before its beacon: slot 20
// passes unused when slot 21 starts, slot 40 waits for its late beacon.
TEST(SlottedAlohaNode, WaitsForEachFramesBeaconAndCountsThroughALostOne) {
  SlottedAlohaNode node = make_node(1.0);
  MacActions out;
  node.handle_frame(0, beacon_frame(0), out);
  for (std::uint64_t slot = 0; slot < 40; ++slot) run_slot(node, slot, slot != 20);
  EXPECT_EQ(node.stats().data_frames_sent, 38u);  // slots 1..19 and 21..39
  EXPECT_EQ(node.slots_without_beacon(), 1u);
  EXPECT_EQ(node.slots_skipped(), 0u);
  EXPECT_EQ(node.next_wakeup(), 410 * kMillisecond);  // slot 40 waits for its beacon
  node.handle_timer(400 * kMillisecond, out);  // slot 40 by the node's own count: too early
  EXPECT_TRUE(out.empty());
  node.handle_frame(401 * kMillisecond, beacon_frame(40), out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(node.next_wakeup(), 401 * kMillisecond);
  node.handle_timer(401 * kMillisecond, out);
  ASSERT_EQ(sent_data(out).size(), 1u);
  EXPECT_EQ(sent_data(out)[0].generation_step, 39);
  out.clear();
  EXPECT_EQ(node.next_wakeup(), std::nullopt);  // an empty buffer
  node.handle_update(403 * kMillisecond, update(2, 40, 40), out);
  EXPECT_EQ(node.next_wakeup(), 411 * kMillisecond);  // slot 41 on the new grid
  node.handle_timer(410 * kMillisecond, out);  // the old grid's slot 41: too early now
  EXPECT_TRUE(out.empty());
  node.handle_timer(411 * kMillisecond, out);
  ASSERT_EQ(sent_data(out).size(), 1u);
  EXPECT_EQ(sent_data(out)[0].generation_step, 40);
  EXPECT_EQ(node.slot_clock().slot_at(411 * kMillisecond), 41u);
  node.handle_update(413 * kMillisecond, update(2, 41, 41), out);
  EXPECT_EQ(node.next_wakeup(), 421 * kMillisecond);
}

// A beacon at exactly the start of its slot on the node's count: the node acts on that slot
// once, at the beacon, whether the runtime calls the timer before the beacon (early: the slot
// waits for it) or after.
//
//   time (ms)   200 (slot 20 on the node's count)
//   order A     timer (nothing: slot 20 waits) → beacon(20): next wakeup 200 → timer (sends)
//   order B     beacon(20): next wakeup 200 → timer (sends)
TEST(SlottedAlohaNode, ABeaconAtASlotStartActsOnThatSlotOnce) {
  for (const bool beacon_first : {false, true}) {
    SlottedAlohaNode node = make_node(1.0);
    MacActions out;
    node.handle_frame(0, beacon_frame(0), out);
    for (std::uint64_t slot = 0; slot < 20; ++slot) run_slot(node, slot);
    out.clear();
    if (!beacon_first) {
      EXPECT_EQ(node.next_wakeup(), 210 * kMillisecond);
      node.handle_timer(200 * kMillisecond, out);
      EXPECT_TRUE(out.empty());
    }
    node.handle_frame(200 * kMillisecond, beacon_frame(20), out);
    EXPECT_EQ(node.next_wakeup(), 200 * kMillisecond);
    node.handle_timer(200 * kMillisecond, out);
    EXPECT_EQ(out.transmit.size(), 1u) << "beacon first: " << beacon_first;
    node.handle_timer(200 * kMillisecond, out);
    EXPECT_EQ(out.transmit.size(), 1u);
    node.handle_update(203 * kMillisecond, update(2, 20, 20), out);
    EXPECT_EQ(node.next_wakeup(), 210 * kMillisecond);
  }
}

// A coin drawn ahead for a frame's first slot whose beacon never comes is spent there: the
// node draws a fresh one for the next slot. Against a reference that draws one coin per slot
// that starts with an update, acted on or not (p = 0.5, beacons of every other frame lost).
TEST(SlottedAlohaNode, AFramesFirstSlotWithoutBeaconSpendsItsCoin) {
  const double p = 0.5;
  SlottedAlohaNode node = make_node(p, 5);
  RandomStream reference(5, StreamPurpose::test, 2);
  MacActions out;
  node.handle_frame(0, beacon_frame(0), out);
  std::uint64_t coins_lost = 0;  // successes in slots without their beacon
  for (std::uint64_t slot = 0; slot < 2000; ++slot) {
    const bool beacon_heard = slot % 40 != 20;
    const MacActions sent = run_slot(node, slot, beacon_heard);
    // From slot 1 on every slot starts with an update (LCFS, one per slot, 3 ms in).
    const bool coin = slot >= 1 && reference.bernoulli(p);
    if (coin && !beacon_heard) ++coins_lost;
    ASSERT_EQ(sent.transmit.size(), coin && beacon_heard ? 1u : 0u) << "slot " << slot;
  }
  // The node waited only in those (a failed coin's slot passes without a wakeup).
  EXPECT_GT(coins_lost, 10u);
  EXPECT_EQ(node.slots_without_beacon(), coins_lost);
}

TEST(SlottedAlohaNode, IgnoresBeaconsNotFromTheGatewayToEveryoneAndAcks) {
  SlottedAlohaNode node = make_node(1.0);
  MacActions out;
  node.handle_frame(0, beacon_frame(0, gateway_address, node_address(2)), out);
  node.handle_frame(0, beacon_frame(0, node_address(3)), out);
  node.handle_frame(0, testing::ack_frame(2, 0, 0, node_address(2)), out);
  EXPECT_EQ(node.next_wakeup(), std::nullopt);
  EXPECT_TRUE(out.empty());
}

// Drawing ahead changes when the coins are drawn, not which: against a reference that draws
// one bernoulli(p) from the same stream at every slot start that finds an update. The plant
// skips every 7th update (so the buffer is sometimes empty at a slot start) and a beacon comes
// at every 20th slot start, before its timer.
TEST(SlottedAlohaNode, CoinsDrawnAheadAreTheCoinsOfEachSlot) {
  for (const double p : {0.3, 0.05, 1.0}) {
    SlottedAlohaNode node = make_node(p, 7);
    RandomStream reference(7, StreamPurpose::test, 2);
    bool reference_holds = false;
    std::uint64_t reference_coins = 0;
    for (std::uint64_t slot = 0; slot < 3000; ++slot) {
      MacActions out;
      if (slot % 20 == 0) node.handle_frame(slot_start(slot), beacon_frame(slot), out);
      bool reference_sends = false;
      if (reference_holds) {
        ++reference_coins;
        reference_sends = reference.bernoulli(p);
        reference_holds = !reference_sends;
      }
      const std::optional<TimeNs> wake = node.next_wakeup();
      if (wake && *wake <= slot_start(slot)) {
        ASSERT_EQ(*wake, slot_start(slot)) << "p = " << p << ", slot " << slot;
        node.handle_timer(slot_start(slot), out);
      }
      ASSERT_EQ(out.transmit.size(), reference_sends ? 1u : 0u) << "p = " << p << ", slot " << slot;
      if (slot % 7 != 3) {
        node.handle_update(slot_start(slot) + phase_ns,
                           update(2, static_cast<Step>(slot), static_cast<std::uint32_t>(slot)),
                           out);
        reference_holds = true;
      }
      ASSERT_LE(out.transmit.size(), reference_sends ? 1u : 0u);
    }
    EXPECT_GE(node.slots_with_update(), reference_coins) << "p = " << p;
  }
}

std::vector<Frame> run_seeded(std::uint64_t seed) {
  SlottedAlohaNode node = make_node(0.5, seed);
  MacActions out;
  node.handle_frame(0, beacon_frame(0), out);
  std::vector<Frame> frames;
  for (std::uint64_t slot = 0; slot < 200; ++slot) {
    const MacActions sent = run_slot(node, slot);
    frames.insert(frames.end(), sent.transmit.begin(), sent.transmit.end());
  }
  return frames;
}

// Another seed giving the same 200 coin flips has probability 2^-199.
TEST(SlottedAlohaNode, SameSeedSameActions) {
  EXPECT_EQ(run_seeded(42), run_seeded(42));
  EXPECT_NE(run_seeded(42), run_seeded(43));
}

TEST(SlottedAlohaNode, RejectsAMissingOrInvalidProbability) {
  const RandomStream random(1, StreamPurpose::test, 1);
  EXPECT_THROW(SlottedAlohaNode(1, SlottedAlohaNodeConfig{}, random), std::invalid_argument);
  EXPECT_THROW(SlottedAlohaNode(1, SlottedAlohaNodeConfig{1.5, QueueDiscipline::lcfs}, random),
               std::invalid_argument);
  EXPECT_THROW(SlottedAlohaNode(1, SlottedAlohaNodeConfig{-0.1, QueueDiscipline::lcfs}, random),
               std::invalid_argument);
  EXPECT_THROW(
      SlottedAlohaNode(no_loop, SlottedAlohaNodeConfig{0.5, QueueDiscipline::lcfs}, random),
      std::invalid_argument);
  EXPECT_NO_THROW(SlottedAlohaNode(1, SlottedAlohaNodeConfig{0.0, QueueDiscipline::lcfs}, random));
}

// p = 1, loop 2: it sends in every slot after the first (slot 0's update comes 3 ms into it);
// a beacon with a slot duration of 0 is rejected, an ACK ignored.
//   slot       0          1          2
//   plant      ν=0 (3 ms) ν=1        ν=2
//   node 2     -          tx ν=0     tx ν=1
TEST(SlottedAlohaNode, CountsUpdatesFramesAndRejectsABeaconWithoutSlotDuration) {
  SlottedAlohaNode node = make_node(1.0);
  MacActions out;
  node.handle_frame(0, beacon_frame(0), out);
  for (std::uint64_t slot = 0; slot < 3; ++slot) run_slot(node, slot);
  Frame broken = beacon_frame(20);
  std::get<Beacon>(broken.payload).slot_duration_us = 0;
  node.handle_frame(slot_start(2) + 5 * kMillisecond, broken, out);
  node.handle_frame(slot_start(2) + 6 * kMillisecond,
                    testing::ack_frame(2, 1, 1, node_address(2)), out);
  MacStats expected;
  expected.updates_received = 3;
  expected.data_frames_sent = 2;
  expected.frames_received = 3;
  expected.frames_rejected = 1;
  expected.frames_ignored = 1;
  EXPECT_EQ(node.stats(), expected);
}

}  // namespace
}  // namespace ncsmac::mac
