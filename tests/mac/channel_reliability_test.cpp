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

TEST(ChannelReliability, RejectsTimeGoingBackAndUnknownLoops) {
  ChannelReliability r(2);
  r.on_poll_sent(10 * ms, 1);
  EXPECT_THROW(r.on_poll_sent(5 * ms, 2), std::logic_error);
  EXPECT_THROW((void)r.reliability(3, 10 * ms), std::out_of_range);
  EXPECT_THROW((void)r.reliability(0, 10 * ms), std::out_of_range);
  EXPECT_THROW(ChannelReliability(2, 0), std::invalid_argument);
}

}  // namespace
}  // namespace ncsmac::mac
