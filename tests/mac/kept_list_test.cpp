// KeptList: a list that keeps its elements' storage across clear(), of frames (FrameList) and
// of updates (UpdateList, whose push_back assigns by assign_data).
#include "ncsmac/mac/kept_list.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace ncsmac::mac {
namespace {

Data update(LoopId loop, Step step, std::vector<double> state) {
  Data d;
  d.loop_id = loop;
  d.update_sequence = static_cast<std::uint32_t>(step);
  d.generation_step = step;
  d.state = std::move(state);
  return d;
}

// A data frame carrying update(loop, step, state).
Frame data_frame(LoopId loop, Step step, std::vector<double> state) {
  return Frame{MacHeader{static_cast<std::uint16_t>(step), node_address(loop), gateway_address},
               update(loop, step, std::move(state))};
}

Frame poll_frame(LoopId loop) {
  return Frame{MacHeader{7, gateway_address, node_address(loop)}, Poll{loop}};
}

TEST(KeptListOfFrames, HoldsWhatWasPushedInOrder) {
  FrameList list;
  EXPECT_TRUE(list.empty());
  const Frame first = data_frame(1, 5, {1.5});
  list.push_back(first);
  list.push_back(poll_frame(2));
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list.front(), first);
  EXPECT_EQ(list.at(1), poll_frame(2));
  EXPECT_EQ(list.back(), poll_frame(2));
  const std::vector<Frame> copied(list.begin(), list.end());
  EXPECT_EQ(copied, (std::vector<Frame>{first, poll_frame(2)}));
  EXPECT_THROW((void)list.at(2), std::out_of_range);
}

TEST(KeptListOfFrames, ComparesOnlyTheFramesInTheList) {
  FrameList a;
  FrameList b;
  a.push_back(poll_frame(1));
  a.push_back(poll_frame(2));
  a.clear();
  a.push_back(poll_frame(3));  // a keeps poll_frame(2) past its end
  b.push_back(poll_frame(3));
  EXPECT_EQ(a, b);
  b.push_back(poll_frame(2));
  EXPECT_FALSE(a == b);
}

// The point of the list: a data frame added after clear() lands in the element of an earlier
// data frame, and assign_payload writes its state into that element's storage.
TEST(KeptListOfFrames, ClearKeepsTheStorageThatAddHandsOutAgain) {
  FrameList list;
  list.push_back(data_frame(1, 5, {1.5}));
  const double* storage = std::get<Data>(list.front().payload).state.data();
  list.clear();
  EXPECT_TRUE(list.empty());
  EXPECT_EQ(list.begin(), list.end());
  // Had clear() freed the state, this block of its size would likely take its place (malloc
  // hands back the chunk freed last), and the frame below would get other storage.
  const std::vector<double> occupant(1, 0.0);
  const Frame next = data_frame(1, 6, {-2.5});
  Frame& element = list.add();
  element.header = next.header;
  assign_payload(element, std::get<Data>(next.payload));
  EXPECT_EQ(list.size(), 1u);
  EXPECT_EQ(list.front(), next);
  EXPECT_EQ(std::get<Data>(list.front().payload).state.data(), storage);
  // Another type into a kept data element, and data into a kept poll element.
  list.clear();
  list.push_back(poll_frame(4));
  EXPECT_EQ(list.front(), poll_frame(4));
  Frame& again = list.add();
  assign_payload(again, std::get<Data>(next.payload));
  EXPECT_EQ(std::get<Data>(again.payload), std::get<Data>(next.payload));
}

TEST(KeptListOfUpdates, HoldsWhatWasPushedInOrder) {
  UpdateList list;
  EXPECT_TRUE(list.empty());
  list.push_back(update(1, 5, {1.5}));
  list.push_back(update(2, 6, {2.5, -3.0}));
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list.front(), update(1, 5, {1.5}));
  EXPECT_EQ(list[1], update(2, 6, {2.5, -3.0}));
  const std::vector<Data> copied(list.begin(), list.end());
  EXPECT_EQ(copied, (std::vector<Data>{update(1, 5, {1.5}), update(2, 6, {2.5, -3.0})}));
}

TEST(KeptListOfUpdates, ClearEmptiesItAndReusedElementsTakeTheNewValues) {
  UpdateList list;
  list.push_back(update(1, 5, {1.5}));
  list.push_back(update(2, 6, {2.5, -3.0}));
  list.clear();
  EXPECT_TRUE(list.empty());
  EXPECT_EQ(list.begin(), list.end());
  // Reused elements with other state sizes (one entry into a two-entry element and back).
  list.push_back(update(3, 7, {4.0, 5.0, 6.0}));
  list.push_back(update(4, 8, {7.0}));
  list.push_back(update(5, 9, {8.0}));
  ASSERT_EQ(list.size(), 3u);
  EXPECT_EQ(list[0], update(3, 7, {4.0, 5.0, 6.0}));
  EXPECT_EQ(list[1], update(4, 8, {7.0}));
  EXPECT_EQ(list[2], update(5, 9, {8.0}));
  EXPECT_EQ(list.end() - list.begin(), 3);
}

TEST(KeptListOfUpdates, ClearKeepsTheStateStorageThatPushBackFillsAgain) {
  UpdateList list;
  list.push_back(update(1, 5, {1.5}));
  const double* storage = list.front().state.data();
  list.clear();
  const std::vector<double> occupant(1, 0.0);  // as in the frame test above
  const Data next = update(1, 6, {-2.5});
  list.push_back(next);  // a copy into the kept element (an rvalue would bring its own storage)
  EXPECT_EQ(list.front(), next);
  EXPECT_EQ(list.front().state.data(), storage);
}

}  // namespace
}  // namespace ncsmac::mac
