// DataFrameSequencer: the header of a node's data frames, appended to a transmit list.
#include "ncsmac/mac/data_frame_sequencer.hpp"
#include "ncsmac/mac/mac_actions.hpp"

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

TEST(DataFrameSequencer, AppendsHeaderAndPayloadWithSequencesCountingUp) {
  DataFrameSequencer frames(3);
  MacActions out;
  out.transmit.emplace_back(MacHeader{99, broadcast_address, 42}, Poll{9});
  frames.send(update(3, 10, 1.25), out.transmit);
  ASSERT_EQ(out.transmit.size(), 2u);
  EXPECT_EQ(out.transmit[0], (Frame{MacHeader{99, broadcast_address, 42}, Poll{9}}));  // kept
  EXPECT_EQ(out.transmit[1].header, (MacHeader{0, node_address(3), gateway_address}));
  EXPECT_EQ(std::get<Data>(out.transmit[1].payload), update(3, 10, 1.25));
  frames.send(update(3, 11, -4.0), out.transmit);
  ASSERT_EQ(out.transmit.size(), 3u);
  EXPECT_EQ(out.transmit[2].header.sequence, 1);
  EXPECT_EQ(std::get<Data>(out.transmit[2].payload), update(3, 11, -4.0));
}

TEST(DataFrameSequencer, RejectsAnotherLoopsUpdate) {
  DataFrameSequencer frames(1);
  MacActions out;
  EXPECT_THROW(frames.send(update(2, 1, 0.5), out.transmit), std::invalid_argument);
  EXPECT_TRUE(out.transmit.empty());  // a wrong update leaves no frame behind
  EXPECT_THROW(DataFrameSequencer{no_loop}, std::invalid_argument);
}

}  // namespace
}  // namespace ncsmac::mac
