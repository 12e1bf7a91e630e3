// UpdateBuffer: LCFS keeps only the newest update, FCFS serves the oldest and drops when full.
#include "ncsmac/mac/update_buffer.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace ncsmac::mac {
namespace {

Data update(std::uint32_t sequence) {
  Data d;
  d.loop_id = 1;
  d.update_sequence = sequence;
  d.generation_step = sequence;
  d.state = {static_cast<double>(sequence)};
  return d;
}

TEST(UpdateBuffer, LcfsReplacesTheUnsentUpdate) {
  UpdateBuffer buffer;
  EXPECT_TRUE(buffer.empty());
  EXPECT_EQ(buffer.push(update(1)), 0u);
  EXPECT_EQ(buffer.push(update(2)), 1u);
  EXPECT_EQ(buffer.push(update(3)), 1u);
  EXPECT_EQ(buffer.size(), 1u);
  EXPECT_EQ(buffer.front().update_sequence, 3u);
  buffer.drop_front();
  EXPECT_TRUE(buffer.empty());
}

// An LCFS buffer holds its update in place, state included, across drop_front and push: the
// per-sample path of a node that sends every update allocates nothing.
TEST(UpdateBuffer, LcfsKeepsItsStorageAcrossDropAndPush) {
  UpdateBuffer buffer;
  buffer.push(update(1));
  const double* storage = buffer.front().state.data();
  buffer.drop_front();
  buffer.push(update(2));
  EXPECT_EQ(buffer.front().state.data(), storage);
  EXPECT_EQ(buffer.front().update_sequence, 2u);
}

TEST(UpdateBuffer, FcfsServesOldestFirstAndDropsTheOldestWhenFull) {
  UpdateBuffer buffer(QueueDiscipline::fcfs, 2);
  buffer.push(update(1));
  buffer.push(update(2));
  EXPECT_EQ(buffer.push(update(3)), 1u);  // 1 is dropped
  EXPECT_EQ(buffer.front().update_sequence, 2u);
  buffer.drop_front();
  EXPECT_EQ(buffer.front().update_sequence, 3u);
  buffer.drop_front();
  EXPECT_TRUE(buffer.empty());
}

TEST(UpdateBuffer, DropOnEmptyIsALogicError) {
  UpdateBuffer buffer;
  EXPECT_THROW(buffer.drop_front(), std::logic_error);
  EXPECT_THROW(UpdateBuffer(QueueDiscipline::fcfs, 0), std::invalid_argument);
}

}  // namespace
}  // namespace ncsmac::mac
