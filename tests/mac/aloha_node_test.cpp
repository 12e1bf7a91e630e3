// AlohaNode: pure ALOHA sends every update the moment the plant hands it over.
//
//   time (ms)   3        13       23
//   plant       u0       u1       u2          (loop 4, steps 0, 1, 2)
//   node        D(seq 0) D(seq 1) D(seq 2)    at once, to the GW; no timer, deaf to all frames
#include "ncsmac/mac/aloha_node.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "random_access_test_support.hpp"

namespace ncsmac::mac {
namespace {

using testing::ack_frame;
using testing::beacon_frame;
using testing::sent_data;
using testing::update;

TEST(AlohaNode, SendsEveryUpdateAtOnceWithIncreasingSequence) {
  AlohaNode node(4);
  EXPECT_EQ(node.loop(), 4);
  EXPECT_EQ(node.next_wakeup(), std::nullopt);
  for (std::uint32_t k = 0; k < 3; ++k) {
    MacActions out;
    const Data u = update(4, k, 100 + k);
    node.handle_update(3 * kMillisecond + k * 10 * kMillisecond, u, out);
    ASSERT_EQ(out.transmit.size(), 1u);
    EXPECT_TRUE(out.deliver.empty());
    const Frame& frame = out.transmit[0];
    EXPECT_EQ(frame.header.sequence, k);
    EXPECT_EQ(frame.header.source, node_address(4));
    EXPECT_EQ(frame.header.destination, gateway_address);
    EXPECT_EQ(std::get<Data>(frame.payload), u);
    EXPECT_EQ(frame_problem(frame), std::nullopt);
    EXPECT_EQ(node.next_wakeup(), std::nullopt);
  }
  EXPECT_EQ(node.stats().data_frames_sent, 3u);
}

TEST(AlohaNode, IgnoresEveryFrameAndTimer) {
  AlohaNode node(1);
  MacActions out;
  node.handle_frame(0, beacon_frame(0), out);
  node.handle_frame(1, ack_frame(1, 0, 0, node_address(1)), out);
  node.handle_timer(2, out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(node.next_wakeup(), std::nullopt);
  node.handle_update(3, update(1, 0, 0), out);
  ASSERT_EQ(out.transmit.size(), 1u);
  EXPECT_EQ(out.transmit[0].header.sequence, 0);  // the ignored frames changed no counter
}

TEST(AlohaNode, SequenceWrapsAtTwoToTheSixteen) {
  AlohaNode node(1);
  MacActions out;
  for (std::uint32_t k = 0; k <= 65536; ++k) {
    out.clear();
    node.handle_update(0, update(1, k, k), out);
  }
  ASSERT_EQ(out.transmit.size(), 1u);
  EXPECT_EQ(out.transmit[0].header.sequence, 0);  // frame number 65536
  EXPECT_EQ(node.stats().data_frames_sent, 65537u);
}

TEST(AlohaNode, RejectsAnInvalidLoopAndAnotherLoopsUpdate) {
  EXPECT_THROW(AlohaNode{no_loop}, std::invalid_argument);
  EXPECT_THROW(AlohaNode{broadcast_address}, std::invalid_argument);
  AlohaNode node(1);
  MacActions out;
  EXPECT_THROW(node.handle_update(0, update(2, 0, 0), out), std::invalid_argument);
  EXPECT_TRUE(out.empty());
}

// Every update goes out at once, nothing is dropped, every frame heard is ignored.
TEST(AlohaNode, CountsUpdatesSentAndFramesIgnored) {
  AlohaNode node(1);
  MacActions out;
  node.handle_update(0, update(1, 0, 0), out);
  node.handle_update(10 * kMillisecond, update(1, 1, 1), out);
  node.handle_frame(11 * kMillisecond, beacon_frame(0), out);
  node.handle_frame(12 * kMillisecond, ack_frame(1, 1, 1, node_address(1)), out);
  MacStats expected;
  expected.updates_received = 2;
  expected.data_frames_sent = 2;
  expected.frames_received = 2;
  expected.frames_ignored = 2;
  EXPECT_EQ(node.stats(), expected);
}

}  // namespace
}  // namespace ncsmac::mac
