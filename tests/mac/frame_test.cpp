#include "ncsmac/mac/frame.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <stdexcept>

namespace ncsmac::mac {
namespace {

using ::testing::HasSubstr;

Frame beacon_frame(std::uint16_t frame_length_slots, const Schedule& schedule) {
  return Frame{{1, gateway_address, broadcast_address},
               Beacon{frame_length_slots, 10'000, 0, schedule}};
}

Frame data_frame(std::size_t state_entries) {
  return Frame{{1, node_address(1), gateway_address},
               Data{1, 1, 1, UpdateState(state_entries, 0.5)}};
}

TEST(Frame, TypeFollowsThePayload) {
  EXPECT_EQ(beacon_frame(20, {}).type(), FrameType::beacon);
  EXPECT_EQ((Frame{{}, Poll{1}}).type(), FrameType::poll);
  EXPECT_EQ(data_frame(1).type(), FrameType::data);
  EXPECT_EQ((Frame{{}, Ack{1, 1, 1}}).type(), FrameType::ack);
}

TEST(Frame, TypeValuesAreTheWireValues) {
  EXPECT_EQ(static_cast<int>(FrameType::beacon), 1);
  EXPECT_EQ(static_cast<int>(FrameType::poll), 2);
  EXPECT_EQ(static_cast<int>(FrameType::data), 3);
  EXPECT_EQ(static_cast<int>(FrameType::ack), 4);
}

TEST(Frame, NamesItsTypes) {
  EXPECT_STREQ(name(FrameType::beacon), "beacon");
  EXPECT_STREQ(name(FrameType::poll), "poll");
  EXPECT_STREQ(name(FrameType::data), "data");
  EXPECT_STREQ(name(FrameType::ack), "ack");
  EXPECT_STREQ(name(static_cast<FrameType>(9)), "unknown");
}

TEST(Frame, LoopNodesHaveTheLoopIdAsAddress) {
  EXPECT_EQ(node_address(1), 1);
  EXPECT_EQ(node_address(15), 15);
  EXPECT_EQ(gateway_address, 0);
  EXPECT_EQ(broadcast_address, 0xFFFF'FFFFU);
  EXPECT_NE(node_address(max_loop_id), broadcast_address);
  EXPECT_EQ(node_address(100'000), 100'000U);  // past the wire format's 16 bits
}

TEST(FrameProblem, AcceptsFramesAtTheLimits) {
  EXPECT_EQ(frame_problem(beacon_frame(1, {})), std::nullopt);
  EXPECT_EQ(frame_problem(beacon_frame(1024, {})), std::nullopt);
  EXPECT_EQ(frame_problem(beacon_frame(1024, Schedule(1024, max_loop_id))),
            std::nullopt);
  EXPECT_EQ(frame_problem(beacon_frame(3, {no_loop, 1, 2})), std::nullopt);
  EXPECT_EQ(frame_problem(data_frame(1)), std::nullopt);
  EXPECT_EQ(frame_problem(data_frame(16)), std::nullopt);
  EXPECT_EQ(frame_problem(Frame{{0, 1, 0}, Poll{max_loop_id}}), std::nullopt);
  EXPECT_EQ(frame_problem(Frame{{0, 0, broadcast_address}, Ack{1, 0, -1}}), std::nullopt);
}

TEST(FrameProblem, RejectsBeaconsOutsideTheLimits) {
  EXPECT_THAT(frame_problem(beacon_frame(0, {})).value(), HasSubstr("frame_length_slots is 0"));
  EXPECT_THAT(frame_problem(beacon_frame(1025, {})).value(),
              HasSubstr("frame_length_slots is 1025"));
  EXPECT_THAT(frame_problem(beacon_frame(4, {1, 2, 3})).value(),
              HasSubstr("schedule has 3 entries"));
  EXPECT_THAT(frame_problem(beacon_frame(2, {1, 0xFFFF'FFFF})).value(),
              HasSubstr("schedule[1] is 4294967295"));
  Frame zero_slot = beacon_frame(20, {});
  std::get<Beacon>(zero_slot.payload).slot_duration_us = 0;
  EXPECT_THAT(frame_problem(zero_slot).value(), HasSubstr("slot_duration_us"));
}

// A state of more than 16 entries or a schedule of more than 1024 cannot be built at all
// (UpdateState, Schedule); the decoder rejects their counts (WireFormatDecode).
TEST(FrameProblem, RejectsDataWithoutStateAndTooLargeFieldsCannotBeBuilt) {
  EXPECT_THAT(frame_problem(data_frame(0)).value(), HasSubstr("data.state has 0 entries"));
  EXPECT_THROW(data_frame(17), std::length_error);
  EXPECT_THROW(Schedule(max_frame_length_slots + 1, 1), std::length_error);
}

TEST(FrameProblem, RejectsLoopIdsThatNameNoLoop) {
  EXPECT_THAT(frame_problem(Frame{{}, Poll{0}}).value(), HasSubstr("poll.loop_id is 0"));
  EXPECT_THAT(frame_problem(Frame{{}, Poll{0xFFFF'FFFF}}).value(),
              HasSubstr("poll.loop_id is 4294967295"));
  EXPECT_THAT(frame_problem(Frame{{}, Data{0, 0, 0, {1.0}}}).value(),
              HasSubstr("data.loop_id is 0"));
  EXPECT_THAT(frame_problem(Frame{{}, Ack{0, 0, 0}}).value(), HasSubstr("ack.loop_id is 0"));
}

TEST(FrameProblem, RejectsTheBroadcastAddressAsSource) {
  EXPECT_THAT(frame_problem(Frame{{0, broadcast_address, 0}, Poll{1}}).value(),
              HasSubstr("header.source"));
}

}  // namespace
}  // namespace ncsmac::mac
