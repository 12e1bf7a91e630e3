#include "stats_fields.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace ncsmac::radio {
namespace {

using ::testing::HasSubstr;

TEST(StatsFields, EveryCounterHasAFieldAndTheLogLineShowsThem) {
  mac::MacStats mac;
  mac.polls_sent = 12;
  mac.poll_round_trips = 2;
  mac.poll_round_trip_total_ns = 3000;
  RadioCounters counters;
  counters.count_phy_rejected(mac::DecodeErrorCode::bad_crc);
  counters.not_pdus = 4;
  testbed::TimingSummary lateness{10, 50'000, 900'000, 1'200'000};
  const std::vector<StatsField> fields = stats_fields(mac, counters, lateness);
  const std::string line = stats_line(fields);
  EXPECT_THAT(line, HasSubstr("mac_polls_sent=12 "));
  EXPECT_THAT(line, HasSubstr("mac_mean_poll_round_trip_us=1.5 "));
  EXPECT_THAT(line, HasSubstr("phy_rejected=1 "));
  EXPECT_THAT(line, HasSubstr("phy_rejected_bad_crc=1 "));
  EXPECT_THAT(line, HasSubstr("not_pdus=4 "));
  EXPECT_THAT(line, HasSubstr("timer_lateness_count=10 timer_lateness_p50_us=50 "
                              "timer_lateness_p99_us=900 timer_lateness_max_us=1200"));
  // One field per MacStats counter (15 with the mean), 8 port counters, 7 reasons, 4 timings.
  EXPECT_EQ(fields.size(), 15U + 8U + 7U + 4U);
}

}  // namespace
}  // namespace ncsmac::radio
