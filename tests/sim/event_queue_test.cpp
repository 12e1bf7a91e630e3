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

// The reference's next event by (time, kind, sequence).
std::vector<Event>::iterator earliest(std::vector<Event>& reference) {
  return std::min_element(reference.begin(), reference.end(), [](const Event& a, const Event& b) {
    if (a.time != b.time) return a.time < b.time;
    if (a.kind != b.kind) return a.kind < b.kind;
    return a.sequence < b.sequence;
  });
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
      const auto first = earliest(reference);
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


TEST(EventQueue, NegativeTimesComeFirst) {
  EventQueue q;
  q.push(3, EventKind::mac_timer, 1);
  q.push(-5, EventKind::mac_timer, 2);
  q.push(-10, EventKind::transmission_start, 3);
  q.push(0, EventKind::transmission_end, 4);
  EXPECT_EQ(q.top_time(), -10);
  std::vector<TimeNs> times;
  while (!q.empty()) times.push_back(q.pop().time);
  EXPECT_EQ(times, (std::vector<TimeNs>{-10, -5, 0, 3}));
}

// An event pushed later with a reserved sequence number pops where a push at the reservation
// would have put it, also inside a run of one (time, kind) pushed around the reservation.
TEST(EventQueue, AReservedSequenceOrdersWhereAPushThenWould) {
  EventQueue q;
  q.push(7, EventKind::mac_timer, 0);
  q.push(7, EventKind::mac_timer, 1);
  const std::uint64_t reserved = q.reserve_sequence();
  q.push(7, EventKind::mac_timer, 3);
  q.push(7, EventKind::mac_timer, 4);
  q.push(6, EventKind::mac_timer, 9);
  q.push_reserved(7, EventKind::mac_timer, 2, 55, reserved);
  std::vector<std::uint32_t> targets;
  std::vector<std::uint64_t> sequences;
  while (!q.empty()) {
    const Event e = q.pop();
    targets.push_back(e.target);
    sequences.push_back(e.sequence);
    if (e.target == 2) {
      EXPECT_EQ(e.tag, 55u);
    }
  }
  EXPECT_EQ(targets, (std::vector<std::uint32_t>{9, 0, 1, 2, 3, 4}));
  EXPECT_EQ(sequences, (std::vector<std::uint64_t>{5, 0, 1, 2, 3, 4}));
}

// As above with reservations: some sequence numbers are reserved and their events pushed
// later, at a random time not yet passed; the reference orders them by the reserved number.
TEST(EventQueue, MatchesTheTotalOrderWithReservedSequences) {
  EventQueue q;
  std::vector<Event> reference;
  std::vector<std::uint64_t> reserved;
  std::uint64_t state = 987;
  const auto next = [&state] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return state >> 33;
  };
  std::uint64_t sequence = 0;
  TimeNs floor = 0;
  const auto push_reference = [&](TimeNs time, EventKind kind, std::uint32_t target,
                                  std::uint64_t seq) {
    reference.push_back(Event{time, seq, seq, target, kind});
  };
  for (int k = 0; k < 20000; ++k) {
    const std::uint64_t choice = next() % 8;
    if (choice == 0) {
      const std::uint64_t r = q.reserve_sequence();
      ASSERT_EQ(r, sequence);
      reserved.push_back(sequence++);
    } else if (choice == 1 && !reserved.empty()) {
      const std::size_t pick = next() % reserved.size();
      const std::uint64_t seq = reserved[pick];
      reserved.erase(reserved.begin() + static_cast<std::ptrdiff_t>(pick));
      const TimeNs time = floor + static_cast<TimeNs>(next() % 4);
      const auto kind = static_cast<EventKind>(next() % 4);
      q.push_reserved(time, kind, 7, seq, seq);
      push_reference(time, kind, 7, seq);
    } else if (choice < 6 || reference.empty()) {
      const TimeNs time = floor + static_cast<TimeNs>(next() % 4);
      const auto kind = static_cast<EventKind>(next() % 4);
      const int run = next() % 4 == 0 ? static_cast<int>(next() % 20) : 1;
      for (int r = 0; r < run; ++r) {
        q.push(time, kind, 1, sequence);
        push_reference(time, kind, 1, sequence);
        ++sequence;
      }
    } else {
      const auto first = earliest(reference);
      const Event e = q.pop();
      ASSERT_EQ(e.sequence, first->sequence);
      ASSERT_EQ(e.tag, first->tag);
      floor = e.time;
      reference.erase(first);
    }
    ASSERT_EQ(q.size(), reference.size());
  }
}

}  // namespace
}  // namespace ncsmac::sim
