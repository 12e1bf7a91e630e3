// EventQueue: a total order by time, then kind, then insertion order.
#include "ncsmac/sim/event_queue.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace ncsmac::sim {
namespace {

TEST(EventQueue, OrdersByTimeFirst) {
  EventQueue q;
  q.push(30, EventKind::transmission_end, 1);
  q.push(10, EventKind::transmission_start, 2);
  q.push(20, EventKind::sampling_instant, 3);
  ASSERT_EQ(q.size(), 3u);
  EXPECT_EQ(q.pop().time, 10);
  EXPECT_EQ(q.pop().time, 20);
  EXPECT_EQ(q.pop().time, 30);
  EXPECT_TRUE(q.empty());
}

TEST(EventQueue, WithinAnInstantOrdersByKind) {
  EventQueue q;
  q.push(5, EventKind::transmission_start, 0);
  q.push(5, EventKind::mac_timer, 0);
  q.push(5, EventKind::sampling_instant, 0);
  q.push(5, EventKind::transmission_end, 0);
  std::vector<EventKind> kinds;
  while (!q.empty()) kinds.push_back(q.pop().kind);
  EXPECT_EQ(kinds, (std::vector<EventKind>{EventKind::transmission_end, EventKind::sampling_instant,
                                            EventKind::mac_timer, EventKind::transmission_start}));
}

TEST(EventQueue, SameTimeAndKindKeepInsertionOrder) {
  EventQueue q;
  for (std::uint32_t target = 0; target < 50; ++target) {
    q.push(7, EventKind::mac_timer, 49 - target, 1000 + target);
  }
  q.push(6, EventKind::mac_timer, 99);
  EXPECT_EQ(q.top().target, 99u);
  q.pop();
  std::uint64_t last_sequence = 0;
  for (std::uint32_t i = 0; i < 50; ++i) {
    const Event e = q.pop();
    EXPECT_EQ(e.target, 49 - i);
    EXPECT_EQ(e.tag, 1000u + i);
    if (i > 0) {
      EXPECT_GT(e.sequence, last_sequence);
    }
    last_sequence = e.sequence;
  }
}

TEST(EventQueue, KindNeverBeatsTime) {
  EventQueue q;
  q.push(2, EventKind::transmission_end, 1);
  q.push(1, EventKind::transmission_start, 2);
  EXPECT_EQ(q.pop().target, 2u);
  EXPECT_EQ(q.pop().target, 1u);
}

}  // namespace
}  // namespace ncsmac::sim
