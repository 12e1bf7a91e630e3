// EventQueue: a total order by time, then kind, then insertion order.
#include "ncsmac/sim/event_queue.hpp"

#include <gtest/gtest.h>

#include <algorithm>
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

// Random pushes and pops, with many repeats of a few (time, kind) keys pushed in runs and
// interleaved, against a reference that sorts by (time, kind, sequence).
TEST(EventQueue, MatchesTheTotalOrderUnderInterleavedPushesAndPops) {
  EventQueue q;
  std::vector<Event> reference;
  std::uint64_t state = 12345;
  const auto next = [&state] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return state >> 33;
  };
  std::uint64_t sequence = 0;
  TimeNs floor = 0;
  for (int k = 0; k < 20000; ++k) {
    if (next() % 3 != 0 || reference.empty()) {
      const TimeNs time = floor + static_cast<TimeNs>(next() % 4);
      const auto kind = static_cast<EventKind>(next() % 4);
      const auto target = static_cast<std::uint32_t>(next() % 1000);
      const int run = next() % 4 == 0 ? static_cast<int>(next() % 20) : 1;
      for (int r = 0; r < run; ++r) {
        q.push(time, kind, target + static_cast<std::uint32_t>(r), sequence);
        reference.push_back(
            Event{time, sequence, sequence, target + static_cast<std::uint32_t>(r), kind});
        ++sequence;
      }
    } else {
      const auto first =
          std::min_element(reference.begin(), reference.end(), [](const Event& a, const Event& b) {
            if (a.time != b.time) return a.time < b.time;
            if (a.kind != b.kind) return a.kind < b.kind;
            return a.sequence < b.sequence;
          });
      ASSERT_EQ(q.top().tag, first->tag);
      const Event e = q.pop();
      ASSERT_EQ(e.tag, first->tag);
      ASSERT_EQ(e.target, first->target);
      ASSERT_EQ(e.sequence, first->sequence);
      floor = e.time;
      reference.erase(first);
    }
    ASSERT_EQ(q.size(), reference.size());
  }
}

}  // namespace
}  // namespace ncsmac::sim
