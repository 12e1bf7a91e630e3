// UpdateList: a list of updates that keeps its elements' storage across clear().
#include "ncsmac/mac/update_list.hpp"

#include <gtest/gtest.h>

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

TEST(UpdateList, HoldsWhatWasPushedInOrder) {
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

TEST(UpdateList, ClearEmptiesItAndReusedElementsTakeTheNewValues) {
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

}  // namespace
}  // namespace ncsmac::mac
