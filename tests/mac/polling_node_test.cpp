// PollingNode: answers polls for its loop with its newest update, and nothing else.
//
//   time (ms)  0        3            5        12        15            17
//   GW         P(1)                  P(1)     P(2)                    P(1)
//   plant 1             ν=0                            ν=1
//   node 1     (none)                tx ν=0   -                       tx ν=1
#include "ncsmac/mac/polling_node.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "same_update.hpp"

namespace ncsmac::mac {
namespace {

constexpr DurationNs ms = kMillisecond;

Frame poll_frame(LoopId loop, NodeAddress destination) {
  return Frame{MacHeader{7, gateway_address, destination}, Poll{loop}};
}

Data update(LoopId loop, Step nu) {
  return Data{loop, static_cast<std::uint32_t>(nu), nu, {1.0, -2.0}};
}

TEST(PollingNode, AnswersEachPollWithTheNewestUpdate) {
  PollingNode node(1);
  MacActions out;
  node.handle_frame(0, poll_frame(1, node_address(1)), out);
  EXPECT_TRUE(out.empty());  // nothing to send yet
  node.handle_update(3 * ms, update(1, 0), out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(node.next_wakeup(), std::nullopt);

  node.handle_frame(5 * ms, poll_frame(1, node_address(1)), out);
  ASSERT_EQ(out.transmit.size(), 1u);
  EXPECT_EQ(out.transmit[0].header, (MacHeader{0, node_address(1), gateway_address}));
  EXPECT_EQ(std::get<Data>(out.transmit[0].payload), update(1, 0));
  EXPECT_EQ(node.last_sent_update(), update(1, 0));

  out.clear();
  node.handle_frame(12 * ms, poll_frame(2, node_address(2)), out);  // for loop 2
  EXPECT_TRUE(out.empty());

  node.handle_update(15 * ms, update(1, 1), out);
  node.handle_frame(17 * ms, poll_frame(1, node_address(1)), out);
  ASSERT_EQ(out.transmit.size(), 1u);
  EXPECT_EQ(out.transmit[0].header.sequence, 1);
  EXPECT_EQ(std::get<Data>(out.transmit[0].payload), update(1, 1));
  EXPECT_EQ(node.stats().data_frames_sent, 2u);
  node.handle_timer(20 * ms, out);
  EXPECT_EQ(out.transmit.size(), 1u);
}

TEST(PollingNode, RepeatsTheSameUpdateWhenNothingNewerCame) {
  PollingNode node(3);
  MacActions out;
  node.handle_update(0, update(3, 4), out);
  node.handle_frame(1 * ms, poll_frame(3, node_address(3)), out);
  node.handle_frame(2 * ms, poll_frame(3, broadcast_address), out);
  ASSERT_EQ(out.transmit.size(), 2u);
  EXPECT_EQ(out.transmit[0].payload, out.transmit[1].payload);
  EXPECT_EQ(out.transmit[1].header.sequence, 1);
}

// A scalar loop's updates (held in place) and a state that changes size in between: the node
// always holds and sends exactly the newest update.
TEST(PollingNode, HoldsTheNewestUpdateWhateverItsSize) {
  PollingNode node(2);
  MacActions out;
  const std::vector<Data> updates = {
      Data{2, 0, 0, {0.5}},
      Data{2, 1, 1, {-0.25}},
      Data{2, 2, 2, {1.0, 2.0, 3.0}},
      Data{2, 3, 3, {4.0}},
      Data{2, 4, 5, {std::bit_cast<double>(std::uint64_t{0x7FF8'0000'0000'1234u})}},
      Data{2, 5, 6, {7.0}}};
  for (std::size_t k = 0; k < updates.size(); ++k) {
    node.handle_update(static_cast<TimeNs>(k) * ms, updates[k], out);
    ASSERT_TRUE(node.newest_update().has_value());
    ASSERT_NO_FATAL_FAILURE(expect_same_update(*node.newest_update(), updates[k]));
    if (k != 4) {  // a poll after each update but one
      out.clear();
      node.handle_frame(static_cast<TimeNs>(k) * ms, poll_frame(2, node_address(2)), out);
      ASSERT_EQ(out.transmit.size(), 1u);
      ASSERT_NO_FATAL_FAILURE(
          expect_same_update(std::get<Data>(out.transmit[0].payload), updates[k]));
      EXPECT_EQ(node.last_sent_update()->generation_step, updates[k].generation_step);
      EXPECT_EQ(node.last_sent_update()->state.size(), updates[k].state.size());
    }
  }
  EXPECT_EQ(node.newest_update()->state[0], 7.0);
  EXPECT_EQ(node.stats().data_frames_sent, 5u);
}

TEST(PollingNode, IgnoresPollsAddressedElsewhereAndOtherFrames) {
  PollingNode node(3);
  MacActions out;
  node.handle_update(0, update(3, 4), out);
  node.handle_frame(1 * ms, poll_frame(3, node_address(4)), out);  // loop 3's poll, sent to 4
  Beacon beacon;
  beacon.frame_length_slots = 1;
  beacon.slot_duration_us = 10'000;
  node.handle_frame(1 * ms, Frame{MacHeader{}, beacon}, out);
  // A poll for this loop from a stranger, or from another node: only the GW polls.
  Frame stranger = poll_frame(3, node_address(3));
  stranger.header.source = 0x0100;
  node.handle_frame(1 * ms, stranger, out);
  stranger.header.source = node_address(1);
  node.handle_frame(1 * ms, stranger, out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(node.stats().data_frames_sent, 0u);
  EXPECT_THROW(PollingNode(0), std::invalid_argument);
}

// Counters: ν=0 and ν=1 come before any poll, so ν=0 is dropped unsent; ν=1 answers two polls
// (a repeat is sent again); a poll for loop 2 and a data frame are ignored.
//   time (ms)  1     2     5       6       7       8
//   plant 1    ν=0   ν=1
//   GW                     P(1)    P(2)    P(1)    data
//   node 1                 tx ν=1  -       tx ν=1  -
TEST(PollingNode, CountsUpdatesAnswersAndIgnoredFrames) {
  PollingNode node(1);
  MacActions out;
  node.handle_update(1 * ms, update(1, 0), out);
  node.handle_update(2 * ms, update(1, 1), out);
  node.handle_frame(5 * ms, poll_frame(1, node_address(1)), out);
  node.handle_frame(6 * ms, poll_frame(2, node_address(2)), out);
  node.handle_frame(7 * ms, poll_frame(1, broadcast_address), out);
  node.handle_frame(8 * ms, Frame{MacHeader{0, node_address(2), gateway_address}, update(2, 0)},
                    out);
  EXPECT_EQ(out.transmit.size(), 2u);
  MacStats expected;
  expected.updates_received = 2;
  expected.updates_dropped = 1;
  expected.data_frames_sent = 2;
  expected.frames_received = 4;
  expected.frames_ignored = 2;
  EXPECT_EQ(node.stats(), expected);
}

// handle_updates against handle_update called per sample (NodeMac's own handle_updates), on
// twin nodes: runs of 1 to 5 samples every 3 ms, a poll for the loop every 7 ms, so that runs
// come with and without an update left unsent.
TEST(PollingNode, HandlesARunOfSamplesAsOneCallPerSample) {
  PollingNode batched(2);
  PollingNode single(2);
  MacActions out_batched;
  MacActions out_single;
  Step next_sample = 0;
  for (std::uint32_t k = 0; k < 40; ++k) {
    const std::uint32_t count = k % 5 + (k % 7 == 3 ? 0 : 1);
    Data u_batched = update(2, next_sample);
    Data u_single = u_batched;
    const TimeNs first = next_sample * 3 * ms;
    EXPECT_EQ(batched.handle_updates(first, 3 * ms, count, u_batched, out_batched), count);
    EXPECT_EQ(single.NodeMac::handle_updates(first, 3 * ms, count, u_single, out_single), count);
    ASSERT_NO_FATAL_FAILURE(expect_same_update(u_batched, u_single));
    next_sample += count;
    if (k % 3 != 1) {
      const TimeNs poll_at = next_sample * 3 * ms;
      batched.handle_frame(poll_at, poll_frame(2, node_address(2)), out_batched);
      single.handle_frame(poll_at, poll_frame(2, node_address(2)), out_single);
    }
    EXPECT_EQ(batched.stats(), single.stats());
    EXPECT_EQ(batched.newest_update(), single.newest_update());
    EXPECT_EQ(out_batched.transmit, out_single.transmit);
  }
  EXPECT_GT(single.stats().updates_dropped, 0u);
  EXPECT_GT(single.stats().data_frames_sent, 10u);
  Data u = update(2, 0);
  EXPECT_THROW(batched.handle_updates(0, ms, 2, u, out_batched), std::logic_error);  // time went back
}

}  // namespace
}  // namespace ncsmac::mac
