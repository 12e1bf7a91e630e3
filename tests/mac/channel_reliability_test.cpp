// ChannelReliability: r = (RX + 1) / (TX + 1) over the last 500 ms (eq. channelrel).
//
//   time (ms)  0     100    200          500    600    700    1100   1200
//   loop 1     P     P+D    P            |      |      |      |      |
//              └─ leaves at 500 ─────────┘      |      |      |      |
//                    └─ P, D leave at 600 ──────┘      |      |      |
//                           └─ P leaves at 700 ────────┘      |      |
//   loop 2                                      P             P      (P@600 leaves at 1100)
//   r loop 1   1/2   2/3    2/4          2/3    1/2    1      1      1
#include "ncsmac/mac/channel_reliability.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

namespace ncsmac::mac {
namespace {

constexpr DurationNs ms = kMillisecond;

TEST(ChannelReliability, CountsPollsAndDataInTheLastHalfSecond) {
  ChannelReliability r(2);
  EXPECT_EQ(r.window(), 500 * ms);
  EXPECT_DOUBLE_EQ(r.reliability(1, 0), 1.0);
  r.on_poll_sent(0, 1);
  EXPECT_DOUBLE_EQ(r.reliability(1, 0), 1.0 / 2.0);
  r.on_poll_sent(100 * ms, 1);
  r.on_data_received(100 * ms, 1);
  EXPECT_DOUBLE_EQ(r.reliability(1, 100 * ms), 2.0 / 3.0);
  r.on_poll_sent(200 * ms, 1);
  EXPECT_DOUBLE_EQ(r.reliability(1, 200 * ms), 2.0 / 4.0);
  EXPECT_EQ(r.polls_in_window(1, 500 * ms - 1), 3u);
  EXPECT_DOUBLE_EQ(r.reliability(1, 500 * ms), 2.0 / 3.0);  // the poll at 0 left
  EXPECT_EQ(r.polls_in_window(1, 500 * ms), 2u);
  r.on_poll_sent(600 * ms, 2);
  EXPECT_DOUBLE_EQ(r.reliability(1, 600 * ms), 1.0 / 2.0);  // poll and data of 100 ms left
  EXPECT_EQ(r.data_in_window(1, 600 * ms), 0u);
  EXPECT_DOUBLE_EQ(r.reliability(1, 700 * ms), 1.0);
  EXPECT_DOUBLE_EQ(r.reliability(2, 700 * ms), 1.0 / 2.0);
  EXPECT_DOUBLE_EQ(r.reliability(2, 1100 * ms - 1), 1.0 / 2.0);
  EXPECT_DOUBLE_EQ(r.reliability(2, 1100 * ms), 1.0);
  EXPECT_DOUBLE_EQ(r.reliability(1, 1200 * ms), 1.0);
}

TEST(ChannelReliability, AnAnswerOutlivingItsPollLiftsRAboveOne) {
  ChannelReliability r(1, 10 * ms);
  r.on_poll_sent(0, 1);
  r.on_data_received(4 * ms, 1);
  EXPECT_DOUBLE_EQ(r.reliability(1, 9 * ms), 1.0);
  EXPECT_DOUBLE_EQ(r.reliability(1, 10 * ms), 2.0);
  EXPECT_DOUBLE_EQ(r.reliability(1, 14 * ms), 1.0);
}

TEST(ChannelReliability, ManyEventsStayExact) {
  ChannelReliability r(1, 500 * ms);
  // A poll every 2 ms, every second one answered 1 ms later, for 10 s. The window at 10 s
  // holds the polls at 9502..9998 ms (249; the one at 9500 just left) and the answers at
  // 9501..9997 ms (125).
  for (TimeNs t = 0; t < 10'000 * ms; t += 2 * ms) {
    r.on_poll_sent(t, 1);
    if (t % (4 * ms) == 0) r.on_data_received(t + ms, 1);
  }
  EXPECT_EQ(r.polls_in_window(1, 10'000 * ms), 249u);
  EXPECT_EQ(r.data_in_window(1, 10'000 * ms), 125u);
  EXPECT_DOUBLE_EQ(r.reliability(1, 10'000 * ms), 126.0 / 250.0);
}

// counts(), next_expiry() and window(), which gives both at once.
TEST(ChannelReliability, CountsAndNextExpiryFollowTheOldestEventHeld) {
  ChannelReliability r(2, 10 * ms);
  constexpr TimeNs none = std::numeric_limits<TimeNs>::max();
  EXPECT_EQ(r.next_expiry(1), none);
  r.on_poll_sent(1 * ms, 1);
  EXPECT_EQ(r.next_expiry(1), 11 * ms);
  r.on_poll_sent(3 * ms, 1);
  r.on_data_received(3 * ms, 1);
  ChannelReliability::Counts c = r.counts(1, 3 * ms);
  EXPECT_EQ(c.data, 1u);
  EXPECT_EQ(c.polls, 2u);
  EXPECT_EQ(r.next_expiry(1), 11 * ms);
  EXPECT_EQ(r.next_expiry(2), none);
  c = r.counts(1, 11 * ms - 1);
  EXPECT_EQ(c.polls, 2u);
  c = r.counts(1, 11 * ms);  // the poll at 1 ms left
  EXPECT_EQ(c.data, 1u);
  EXPECT_EQ(c.polls, 1u);
  EXPECT_EQ(r.next_expiry(1), 13 * ms);
  c = r.counts(1, 13 * ms);
  EXPECT_EQ(c.data, 0u);
  EXPECT_EQ(c.polls, 0u);
  EXPECT_EQ(r.next_expiry(1), none);
  EXPECT_THROW((void)r.next_expiry(0), std::out_of_range);
  EXPECT_THROW((void)r.next_expiry(3), std::out_of_range);
  EXPECT_THROW((void)r.counts(3, 13 * ms), std::out_of_range);
  EXPECT_THROW((void)r.window(0, 13 * ms), std::out_of_range);
  r.on_poll_sent(20 * ms, 2);
  const ChannelReliability::Window w = r.window(2, 25 * ms);
  EXPECT_EQ(w.counts.polls, 1u);
  EXPECT_EQ(w.counts.data, 0u);
  EXPECT_EQ(w.next_expiry, 30 * ms);
  EXPECT_THROW((void)r.window(2, 24 * ms), std::logic_error);  // time went back
}

// Against a brute-force count over every event ever added: three loops, events at random
// (often equal) times, queries in between, so each loop's window fills, empties and refills
// many times over.
TEST(ChannelReliability, MatchesABruteForceCountOverLongRandomRuns) {
  constexpr std::size_t loops = 3;
  constexpr DurationNs window = 5 * ms;
  ChannelReliability r(loops, window);
  std::vector<std::vector<TimeNs>> polls(loops);
  std::vector<std::vector<TimeNs>> data(loops);
  std::mt19937_64 rng(7);
  TimeNs now = 0;
  for (int k = 0; k < 20'000; ++k) {
    now += static_cast<TimeNs>(rng() % 4) * (ms / 4);
    const auto loop = static_cast<LoopId>(1 + rng() % loops);
    const std::uint64_t action = rng() % 8;
    // Bursts: some steps add several events to one loop at once.
    const int repeat = action == 0 ? 1 + static_cast<int>(rng() % 40) : 1;
    for (int j = 0; j < repeat; ++j) {
      if (action < 3) {
        r.on_poll_sent(now, loop);
        polls[loop - 1].push_back(now);
      } else if (action < 5) {
        r.on_data_received(now, loop);
        data[loop - 1].push_back(now);
      }
    }
    const auto in_window = [&](const std::vector<TimeNs>& events) {
      std::size_t n = 0;
      for (const TimeNs e : events) n += now - e < window ? 1 : 0;
      return n;
    };
    const ChannelReliability::Counts c = r.counts(loop, now);
    ASSERT_EQ(c.polls, in_window(polls[loop - 1])) << "step " << k;
    ASSERT_EQ(c.data, in_window(data[loop - 1])) << "step " << k;
    TimeNs oldest = std::numeric_limits<TimeNs>::max();
    for (const auto* events : {&polls[loop - 1], &data[loop - 1]}) {
      for (const TimeNs e : *events) {
        if (now - e < window) oldest = std::min(oldest, e);
      }
    }
    const TimeNs expected = oldest == std::numeric_limits<TimeNs>::max() ? oldest : oldest + window;
    ASSERT_EQ(r.next_expiry(loop), expected) << "step " << k;
    const ChannelReliability::Window w = r.window(loop, now);
    ASSERT_EQ(w.counts.polls, c.polls) << "step " << k;
    ASSERT_EQ(w.counts.data, c.data) << "step " << k;
    ASSERT_EQ(w.next_expiry, expected) << "step " << k;
    ASSERT_DOUBLE_EQ(r.reliability(loop, now),
                     static_cast<double>(c.data + 1) / static_cast<double>(c.polls + 1));
  }
}

TEST(ChannelReliability, RejectsTimeGoingBackAndUnknownLoops) {
  ChannelReliability r(2);
  r.on_poll_sent(10 * ms, 1);
  EXPECT_THROW(r.on_poll_sent(5 * ms, 2), std::logic_error);
  EXPECT_THROW(r.on_data_received(5 * ms, 1), std::logic_error);
  EXPECT_THROW((void)r.counts(1, 5 * ms), std::logic_error);
  EXPECT_THROW(r.on_poll_sent(10 * ms, 3), std::out_of_range);
  EXPECT_THROW(r.on_data_received(10 * ms, 0), std::out_of_range);
  EXPECT_THROW((void)r.reliability(3, 10 * ms), std::out_of_range);
  EXPECT_THROW((void)r.reliability(0, 10 * ms), std::out_of_range);
  EXPECT_THROW(ChannelReliability(2, 0), std::invalid_argument);
}

}  // namespace
}  // namespace ncsmac::mac
