// DataFrameSequencer: the header of a node's data frames, and the frame filled in place.
#include "ncsmac/mac/data_frame_sequencer.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace ncsmac::mac {
namespace {

Data update(LoopId loop, Step step, double x) {
  Data d;
  d.loop_id = loop;
  d.update_sequence = static_cast<std::uint32_t>(step);
  d.generation_step = step;
  d.state = {x};
  return d;
}

TEST(DataFrameSequencer, FillsHeaderAndPayloadWithSequencesCountingUp) {
  DataFrameSequencer frames(3);
  Frame frame{MacHeader{99, broadcast_address, 42}, Poll{9}};  // anything: fill overwrites it
  frames.fill(frame, update(3, 10, 1.25));
  EXPECT_EQ(frame.header, (MacHeader{0, node_address(3), gateway_address}));
  EXPECT_EQ(std::get<Data>(frame.payload), update(3, 10, 1.25));
  frames.fill(frame, update(3, 11, -4.0));
  EXPECT_EQ(frame.header.sequence, 1);
  EXPECT_EQ(std::get<Data>(frame.payload), update(3, 11, -4.0));
  EXPECT_EQ(frames.frames_sent(), 2u);
}

TEST(DataFrameSequencer, ReusesTheStateStorageOfADataFrame) {
  DataFrameSequencer frames(1);
  Frame frame;
  frames.fill(frame, update(1, 1, 0.5));
  const double* storage = std::get<Data>(frame.payload).state.data();
  frames.fill(frame, update(1, 2, 0.75));
  EXPECT_EQ(std::get<Data>(frame.payload).state.data(), storage);
}

TEST(DataFrameSequencer, RejectsAnotherLoopsUpdate) {
  DataFrameSequencer frames(1);
  Frame frame;
  EXPECT_THROW(frames.fill(frame, update(2, 1, 0.5)), std::invalid_argument);
  EXPECT_EQ(frames.frames_sent(), 0u);
  EXPECT_THROW(DataFrameSequencer{no_loop}, std::invalid_argument);
}

}  // namespace
}  // namespace ncsmac::mac
