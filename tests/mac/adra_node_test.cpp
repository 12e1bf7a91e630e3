// AdraNode: slotted ALOHA gated by the node's ACK-based AoI estimate Δ̂ = (s + 1) − ν_ack ≥ δ.
// In every test the plant hands over the update of step k at 10k + 3 ms, so at the start of
// slot k (10k ms) the newest update is step s = k − 1 and, with no ACK, Δ̂ = k − ν_ack.
//
//   time (ms)   0     10    20    30         40          43  45          50    60
//   GW          B(0)                         (ack of u2 lost)  ACK(u3)
//   plant          u0    u1    u2         u3           u4          u5
//   node (δ=3)  |0    |1    |2    |3 Δ̂=3    |4 Δ̂=4            ν_ack=3  |5 Δ̂=2 |6 Δ̂=3
//               -     wait  wait  send u2    send u3                   wait   send u5
#include "ncsmac/mac/adra_node.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <stdexcept>
#include <utility>

#include "ncsmac/mac/random_access_gateway.hpp"
#include "random_access_test_support.hpp"

namespace ncsmac::mac {
namespace {

using testing::ack_frame;
using testing::beacon_frame;
using testing::sent_data;
using testing::slot_ns;
using testing::update;

constexpr LoopId loop_id = 2;
constexpr TimeNs phase_ns = 3 * kMillisecond;

AdraNode make_node(int delta, double p, Step offset = 0, std::uint64_t seed = 1) {
  return AdraNode(loop_id, AdraNodeConfig{delta, p, QueueDiscipline::lcfs, offset},
                  RandomStream(seed, StreamPurpose::test, loop_id));
}

TimeNs slot_start(std::uint64_t slot) {
  return static_cast<TimeNs>(slot) * slot_ns;
}

// The slot start of `slot` (what the node sends there is returned; at a frame's first slot
// after slot 0, whose beacon the tests give themselves, the GW's beacon first), then the update
// of step `slot` 3 ms later. A runtime that calls the node at every slot start, asked or not
// (the node acts on each slot as it starts); its wakeup never lies in the past.
std::vector<Data> run_slot(AdraNode& node, std::uint64_t slot) {
  MacActions out;
  if (slot > 0 && slot % 20 == 0) node.handle_frame(slot_start(slot), beacon_frame(slot), out);
  if (const std::optional<TimeNs> wake = node.next_wakeup()) {
    EXPECT_GE(*wake, slot_start(slot));
  }
  node.handle_timer(slot_start(slot), out);
  const auto step = static_cast<Step>(slot);
  MacActions at_update;
  node.handle_update(slot_start(slot) + phase_ns,
                     update(loop_id, step, static_cast<std::uint32_t>(slot)), at_update);
  EXPECT_TRUE(at_update.empty());
  return sent_data(out);
}

AdraNode synchronised_node(int delta, double p, Step offset = 0, std::uint64_t seed = 1) {
  AdraNode node = make_node(delta, p, offset, seed);
  MacActions out;
  node.handle_frame(0, beacon_frame(0), out);
  return node;
}

TEST(AdraNode, WaitsWhileTheEstimateIsBelowTheThreshold) {
  AdraNode node = synchronised_node(5, 1.0);
  EXPECT_EQ(node.estimated_age(), std::nullopt);
  EXPECT_TRUE(run_slot(node, 0).empty());  // no update yet
  EXPECT_EQ(node.estimated_age(), 1);      // s = 0, ν_ack = 0
  for (std::uint64_t slot = 1; slot < 5; ++slot) {
    EXPECT_TRUE(run_slot(node, slot).empty()) << "slot " << slot << ": Δ̂ = " << slot;
  }
  EXPECT_EQ(node.slots_below_threshold(), 4u);
  EXPECT_EQ(node.estimated_age(), 5);
  const auto sent = run_slot(node, 5);  // Δ̂ = 5 = δ
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_EQ(sent[0].generation_step, 4);
  const auto again = run_slot(node, 6);  // no ACK: Δ̂ = 6, the newest update goes
  ASSERT_EQ(again.size(), 1u);
  EXPECT_EQ(again[0].generation_step, 5);
  EXPECT_EQ(node.slots_eligible(), 2u);
}

TEST(AdraNode, FramesAreNumberedAndAddressedToTheGateway) {
  AdraNode node = synchronised_node(1, 1.0);
  run_slot(node, 0);
  MacActions out;
  node.handle_timer(slot_start(1), out);
  node.handle_timer(slot_start(2), out);  // no new update: the same one again
  ASSERT_EQ(out.transmit.size(), 2u);
  for (std::uint16_t k = 0; k < 2; ++k) {
    const Frame& frame = out.transmit[k];
    EXPECT_EQ(frame.header.sequence, k);
    EXPECT_EQ(frame.header.source, node_address(loop_id));
    EXPECT_EQ(frame.header.destination, gateway_address);
    EXPECT_EQ(std::get<Data>(frame.payload), update(loop_id, 0, 0));
    EXPECT_EQ(frame_problem(frame), std::nullopt);
  }
}

// With δ = 1 and no ACK every slot after the first is eligible: n = 99 999 Bernoulli(p)
// flips, standard error sqrt(p (1 − p) / n) ≈ 0.0014 at p = 0.25; 5 of them are exceeded with
// probability below 1e-6 by a correct coin.
TEST(AdraNode, TransmitsWithProbabilityPAtOrAboveTheThreshold) {
  constexpr std::uint64_t slots = 100'000;
  const double p = 0.25;
  AdraNode node = synchronised_node(1, p, 0, 20261214);
  std::uint64_t sent = 0;
  for (std::uint64_t slot = 0; slot < slots; ++slot) sent += run_slot(node, slot).size();
  EXPECT_EQ(node.slots_eligible(), slots - 1);
  const auto trials = static_cast<double>(node.slots_eligible());
  const double standard_error = std::sqrt(p * (1.0 - p) / trials);
  EXPECT_NEAR(static_cast<double>(sent) / trials, p, 5.0 * standard_error);
}

// The timeline at the top of this file.
TEST(AdraNode, AnAckResetsTheEstimateAndALostAckKeepsItGrowing) {
  AdraNode node = synchronised_node(3, 1.0);
  for (std::uint64_t slot = 0; slot < 3; ++slot) EXPECT_TRUE(run_slot(node, slot).empty());
  auto sent = run_slot(node, 3);
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_EQ(sent[0].generation_step, 2);  // its ACK is lost
  MacActions out;
  node.handle_timer(slot_start(4), out);
  ASSERT_EQ(sent_data(out).size(), 1u);
  EXPECT_EQ(sent_data(out)[0].generation_step, 3);  // Δ̂ = 4: still believed lost
  out.clear();
  node.handle_update(slot_start(4) + phase_ns, update(loop_id, 4, 4), out);
  node.handle_frame(45 * kMillisecond, ack_frame(loop_id, 3, 3, node_address(loop_id)), out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(node.acknowledged_step(), 3);
  EXPECT_EQ(node.stats().acks_received, 1u);
  EXPECT_EQ(node.estimated_age(), 2);      // (4 + 1) − 3
  EXPECT_EQ(node.buffer().size(), 1u);     // u4 stays: it is newer than the ACK
  EXPECT_TRUE(run_slot(node, 5).empty());  // Δ̂ = 2 < 3
  sent = run_slot(node, 6);                // Δ̂ = 3
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_EQ(sent[0].generation_step, 5);
}

// The plant stops after u4; the node re-sends u4 until its ACK comes, then has nothing left.
TEST(AdraNode, ResendsTheSameUpdateUntilAcknowledged) {
  AdraNode node = synchronised_node(2, 1.0);
  for (std::uint64_t slot = 0; slot <= 4; ++slot) run_slot(node, slot);
  MacActions out;
  node.handle_timer(slot_start(5), out);
  node.handle_timer(slot_start(6), out);
  const auto sent = sent_data(out);
  ASSERT_EQ(sent.size(), 2u);
  EXPECT_EQ(sent[0], update(loop_id, 4, 4));
  EXPECT_EQ(sent[1], update(loop_id, 4, 4));
  EXPECT_EQ(out.transmit[1].header.sequence, out.transmit[0].header.sequence + 1);
  out.clear();
  node.handle_frame(slot_start(6) + 4 * kMillisecond,
                    ack_frame(loop_id, 4, 4, node_address(loop_id)), out);
  EXPECT_TRUE(node.buffer().empty());
  node.handle_timer(slot_start(7), out);
  EXPECT_TRUE(out.empty());
}

// A runtime late inside the slot it was woken for: the node acts on that slot.
TEST(AdraNode, ALateTimerActsOnTheSlotThatContainsNow) {
  AdraNode node = synchronised_node(1, 1.0);
  MacActions out;
  node.handle_update(phase_ns, update(loop_id, 0, 0), out);
  ASSERT_EQ(node.next_wakeup(), slot_start(1));
  node.handle_timer(slot_start(1) + 2 * kMillisecond, out);
  EXPECT_EQ(sent_data(out).size(), 1u);
  EXPECT_EQ(node.next_wakeup(), slot_start(2));
}

// A runtime late by more than a slot, with a frame before the timer: the slot it was woken for
// and the one that contains now are gone (their coins taken), and the wakeup moves to a slot
// to come instead of staying in the past, where a runtime would call handle_timer again and
// again at one now.
TEST(AdraNode, ALateTimerMovesTheWakeupPastNow) {
  AdraNode node = synchronised_node(1, 1.0);
  MacActions out;
  node.handle_update(phase_ns, update(loop_id, 0, 0), out);
  ASSERT_EQ(node.next_wakeup(), slot_start(1));
  const TimeNs late = slot_start(2) + 5 * kMillisecond;
  node.handle_frame(late, ack_frame(3, 4, 4, node_address(3)), out);  // another node's: ignored
  node.handle_timer(late, out);
  EXPECT_TRUE(out.empty());
  ASSERT_TRUE(node.next_wakeup().has_value());
  EXPECT_GT(*node.next_wakeup(), late);
  node.handle_timer(*node.next_wakeup(), out);
  EXPECT_EQ(sent_data(out).size(), 1u);
}

TEST(AdraNode, IgnoresAcksOfOtherLoopsAndNodesAndFromOthersThanTheGateway) {
  AdraNode node = synchronised_node(3, 1.0);
  for (std::uint64_t slot = 0; slot <= 5; ++slot) run_slot(node, slot);
  const auto before = node.estimated_age();
  MacActions out;
  const TimeNs now = slot_start(5) + 5 * kMillisecond;  // after run_slot's calls
  node.handle_frame(now, ack_frame(3, 4, 4, node_address(3)), out);        // another node's
  node.handle_frame(now, ack_frame(3, 4, 4, node_address(loop_id)), out);  // another loop
  node.handle_frame(now, ack_frame(loop_id, 4, 4, node_address(3)), out);  // not to this node
  node.handle_frame(now, ack_frame(loop_id, 4, 4, broadcast_address), out);
  node.handle_frame(now, ack_frame(loop_id, 4, 4, node_address(loop_id), node_address(1)), out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(node.acknowledged_step(), 0);
  EXPECT_EQ(node.estimated_age(), before);
  EXPECT_EQ(node.stats().acks_received, 0u);
  // The one for this node and loop from the GW is taken.
  node.handle_frame(now, ack_frame(loop_id, 4, 4, node_address(loop_id)), out);
  EXPECT_EQ(node.acknowledged_step(), 4);
}

TEST(AdraNode, IgnoresOlderAndImpossibleAcks) {
  AdraNode node = synchronised_node(3, 1.0);
  for (std::uint64_t slot = 0; slot <= 7; ++slot) run_slot(node, slot);  // s = 7
  MacActions out;
  const TimeNs now = slot_start(7) + 5 * kMillisecond;  // after run_slot's calls
  node.handle_frame(now, ack_frame(loop_id, 5, 5, node_address(loop_id)), out);
  EXPECT_EQ(node.acknowledged_step(), 5);
  node.handle_frame(now, ack_frame(loop_id, 3, 3, node_address(loop_id)), out);  // older
  node.handle_frame(now, ack_frame(loop_id, 5, 5, node_address(loop_id)), out);  // same again
  node.handle_frame(now, ack_frame(loop_id, 8, 8, node_address(loop_id)), out);  // never sampled
  EXPECT_EQ(node.acknowledged_step(), 5);
  EXPECT_EQ(node.estimated_age(), 3);
  EXPECT_EQ(node.acks_ignored(), 3u);
  EXPECT_EQ(node.stats().acks_received, 1u);
}

// Offset 3: ν_ack starts at −3, so Δ̂ = k + 3 at slot k and δ = 5 is reached in slot 2, three
// slots earlier than without offset; offset −2 delays it to slot 7.
TEST(AdraNode, InitialAgeOffsetStaggersTheFirstTransmission) {
  const std::pair<Step, std::uint64_t> cases[] = {{0, 5}, {3, 2}, {-2, 7}};
  for (const auto& [offset, first_slot] : cases) {
    AdraNode node = synchronised_node(5, 1.0, offset);
    EXPECT_EQ(node.acknowledged_step(), -offset);
    std::uint64_t slot = 0;
    while (run_slot(node, slot).empty() && slot < 20) ++slot;
    EXPECT_EQ(slot, first_slot) << "offset " << offset;
  }
}

TEST(AdraNode, NeverTransmitsBeforeTheFirstBeacon) {
  AdraNode node = make_node(1, 1.0);
  MacActions out;
  for (std::uint64_t k = 0; k < 5; ++k) {
    node.handle_update(slot_start(k) + phase_ns, update(loop_id, static_cast<Step>(k), 0), out);
    node.handle_timer(slot_start(k + 1), out);
    EXPECT_EQ(node.next_wakeup(), std::nullopt);
  }
  EXPECT_TRUE(out.empty());
}

// The gateway's ACK of the node's own frame is one the node accepts (the two sides agree).
TEST(AdraNode, AcceptsTheRandomAccessGatewaysAck) {
  AdraNode node = synchronised_node(2, 1.0);
  RandomAccessGateway gateway(adra_gateway_config(3));
  for (std::uint64_t slot = 0; slot < 2; ++slot) run_slot(node, slot);
  MacActions node_out;
  node.handle_timer(slot_start(2), node_out);
  ASSERT_EQ(node_out.transmit.size(), 1u);
  MacActions gateway_out;
  gateway.handle_frame(slot_start(2) + 2 * kMillisecond, node_out.transmit[0], gateway_out);
  ASSERT_EQ(gateway_out.transmit.size(), 1u);
  node.handle_frame(slot_start(2) + 3 * kMillisecond, gateway_out.transmit[0], node_out);
  EXPECT_EQ(node.acknowledged_step(), 1);
  EXPECT_TRUE(node.buffer().empty());
}

std::vector<Frame> run_seeded(std::uint64_t seed) {
  AdraNode node = synchronised_node(2, 0.5, 0, seed);
  std::vector<Frame> frames;
  for (std::uint64_t slot = 0; slot < 300; ++slot) {
    MacActions out;
    node.handle_timer(slot_start(slot), out);
    frames.insert(frames.end(), out.transmit.begin(), out.transmit.end());
    node.handle_update(slot_start(slot) + phase_ns,
                       update(loop_id, static_cast<Step>(slot), static_cast<std::uint32_t>(slot)),
                       out);
    if (!out.transmit.empty() && slot % 3 == 0) {  // every third slot's frame is acknowledged
      const auto& data = std::get<Data>(out.transmit.back().payload);
      node.handle_frame(
          slot_start(slot) + 5 * kMillisecond,
          ack_frame(loop_id, data.generation_step, data.update_sequence, node_address(loop_id)),
          out);
    }
  }
  return frames;
}

TEST(AdraNode, SameSeedSameActions) {
  const auto first = run_seeded(7);
  EXPECT_GT(first.size(), 50u);
  EXPECT_EQ(first, run_seeded(7));
  EXPECT_NE(first, run_seeded(8));
}

// Waking only when asked changes nothing: a node called at every slot start and one called
// only at its next_wakeup(), with the same seed, updates, beacons (every 20th slot start, but
// every third frame's is lost) and ACKs (of every other frame sent, 1 ms after it), send the
// same frames in the same slots, and neither sends in a frame's first slot without its beacon.
TEST(AdraNode, WakingOnlyWhenAskedSendsWhatWakingEverySlotSends) {
  for (const double p : {0.3, 0.05, 1.0}) {
    AdraNode every_slot = make_node(3, p, 0, 11);
    AdraNode when_asked = make_node(3, p, 0, 11);
    std::optional<Frame> ack_due;
    std::uint64_t acks = 0;
    std::uint64_t sent = 0;
    for (std::uint64_t slot = 0; slot < 3000; ++slot) {
      MacActions a;
      MacActions b;
      const bool frame_start = slot % 20 == 0;
      const bool beacon_lost = frame_start && slot % 60 == 20;
      if (frame_start && !beacon_lost) {
        every_slot.handle_frame(slot_start(slot), beacon_frame(slot), a);
        when_asked.handle_frame(slot_start(slot), beacon_frame(slot), b);
      }
      every_slot.handle_timer(slot_start(slot), a);
      const std::optional<TimeNs> wake = when_asked.next_wakeup();
      if (wake && *wake <= slot_start(slot)) {
        ASSERT_EQ(*wake, slot_start(slot)) << "p = " << p << ", slot " << slot;
        when_asked.handle_timer(slot_start(slot), b);
      }
      ASSERT_EQ(a.transmit, b.transmit) << "p = " << p << ", slot " << slot;
      if (beacon_lost) {
        ASSERT_TRUE(a.transmit.empty()) << "p = " << p << ", slot " << slot;
      }
      for (const Data& d : sent_data(a)) {
        if (sent++ % 2 == 0) ack_due = ack_frame(loop_id, d.generation_step, d.update_sequence,
                                                 node_address(loop_id));
      }
      if (ack_due) {
        every_slot.handle_frame(slot_start(slot) + kMillisecond, *ack_due, a);
        when_asked.handle_frame(slot_start(slot) + kMillisecond, *ack_due, b);
        ack_due.reset();
        ++acks;
      }
      const Data u = update(loop_id, static_cast<Step>(slot), static_cast<std::uint32_t>(slot));
      every_slot.handle_update(slot_start(slot) + phase_ns, u, a);
      when_asked.handle_update(slot_start(slot) + phase_ns, u, b);
    }
    EXPECT_GT(sent, 100u) << "p = " << p;
    EXPECT_GT(acks, 50u) << "p = " << p;
    EXPECT_EQ(every_slot.stats().acks_received, when_asked.stats().acks_received);
    EXPECT_EQ(every_slot.slots_eligible(), when_asked.slots_eligible());
  }
}

AdraNodeConfig config(int delta, double p) {
  AdraNodeConfig c;
  c.age_threshold_delta = delta;
  c.access_probability = p;
  return c;
}

TEST(AdraNode, RejectsMissingOrInvalidParameters) {
  const RandomStream random(1, StreamPurpose::test, 1);
  AdraNodeConfig only_delta;
  only_delta.age_threshold_delta = 3;
  AdraNodeConfig only_p;
  only_p.access_probability = 0.5;
  EXPECT_THROW(AdraNode(1, AdraNodeConfig{}, random), std::invalid_argument);
  EXPECT_THROW(AdraNode(1, only_delta, random), std::invalid_argument);
  EXPECT_THROW(AdraNode(1, only_p, random), std::invalid_argument);
  EXPECT_THROW(AdraNode(1, config(3, 1.01), random), std::invalid_argument);
  EXPECT_THROW(AdraNode(1, config(0, 0.5), random), std::invalid_argument);
  EXPECT_THROW(AdraNode(no_loop, config(3, 0.5), random), std::invalid_argument);
  EXPECT_NO_THROW(AdraNode(1, config(1, 0.0), random));
}

// δ = 1, p = 1, loop 2: the update of slot 0 goes out in slot 1; ν=1 replaces it before its
// ACK (dropped: sent, but not acknowledged); the ACK of ν=1 is accepted and empties the buffer,
// a repeat of it is stale and an ACK of loop 1 is not this node's (both ignored); a beacon of
// 0 µs slots is rejected.
//   time (ms)  0       3     10        13     14                          15          23
//   GW         B(0)                           ACK ν=1, ACK ν=1, ACK(1)    B 0 µs
//   plant              ν=0             ν=1                                            ν=2
//   node 2                   tx ν=0
TEST(AdraNode, CountsAcksUpdatesAndFrames) {
  AdraNode node = synchronised_node(1, 1.0);
  EXPECT_TRUE(run_slot(node, 0).empty());
  EXPECT_EQ(run_slot(node, 1).size(), 1u);
  MacActions out;
  node.handle_frame(14 * kMillisecond, ack_frame(loop_id, 1, 1, node_address(loop_id)), out);
  node.handle_frame(14 * kMillisecond, ack_frame(loop_id, 1, 1, node_address(loop_id)), out);
  node.handle_frame(14 * kMillisecond, ack_frame(1, 1, 1, node_address(1)), out);
  Frame broken = beacon_frame(20);
  std::get<Beacon>(broken.payload).slot_duration_us = 0;
  node.handle_frame(15 * kMillisecond, broken, out);
  EXPECT_TRUE(out.empty());
  EXPECT_TRUE(run_slot(node, 2).empty());  // the buffer was empty at slot 2's start
  EXPECT_EQ(node.acks_ignored(), 1u);
  MacStats expected;
  expected.updates_received = 3;
  expected.updates_dropped = 1;
  expected.data_frames_sent = 1;
  expected.acks_received = 1;
  expected.frames_received = 5;  // B(0), three ACKs, the 0 µs beacon
  expected.frames_ignored = 2;
  expected.frames_rejected = 1;
  EXPECT_EQ(node.stats(), expected);
}

}  // namespace
}  // namespace ncsmac::mac
