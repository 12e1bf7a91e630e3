// The run's KPIs: the network's and the loops', each reading the RunResult / LoopResult field
// of its own name; names unique; the poll times undefined (NaN) without polls.
#include "ncsmac/sim/run_kpis.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <string>

namespace ncsmac::sim {
namespace {

RunResult distinct_run() {
  RunResult r;
  r.network = KpiMeans{1.5, 2.5, 3.5, 4.5, 5.5, 6};
  r.transmissions = 7;
  r.deliveries = 8;
  r.collisions = 9;
  r.poll_round_trips = 10;
  r.mean_poll_round_trip_ms = 11.5;
  r.max_poll_round_trip_ms = 12.5;
  r.poll_timeouts = 14;
  r.late_poll_answers = 15;
  r.diverged = true;
  r.steps_simulated = 13;
  return r;
}

LoopResult distinct_loop() {
  LoopResult l;
  static_cast<KpiMeans&>(l) = KpiMeans{1.5, 2.5, 3.5, 4.5, 5.5, 6};
  l.transmissions = 7;
  l.deliveries = 8;
  l.collisions = 9;
  l.link_losses = 10;
  l.half_duplex_losses = 11;
  l.delivery_share = 0.125;
  return l;
}

template <typename Record, std::size_t N>
std::map<std::string, double> values(const std::array<Kpi<Record>, N>& kpis, const Record& record) {
  std::map<std::string, double> result;
  for (const Kpi<Record>& kpi : kpis) {
    EXPECT_TRUE(result.emplace(std::string(kpi.name), kpi.number(record)).second) << "twice: " << kpi.name;
    EXPECT_FALSE(kpi.unit.empty()) << kpi.name;
    EXPECT_FALSE(kpi.meaning.empty()) << kpi.name;
  }
  return result;
}

TEST(RunKpis, TheNetworkKpisReadTheFieldsOfTheirNames) {
  const std::map<std::string, double> expected = {
      {"mean_aoi", 1.5},       {"mean_mse", 2.5},         {"mean_nmse", 3.5},
      {"mean_estimation_error_sq", 4.5}, {"mean_lqg_cost", 5.5}, {"max_aoi", 6},
      {"transmissions", 7},    {"deliveries", 8},         {"collisions", 9},
      {"poll_round_trips", 10}, {"mean_poll_round_trip_ms", 11.5}, {"max_poll_round_trip_ms", 12.5},
      {"poll_timeouts", 14},   {"late_poll_answers", 15},
      {"diverged", 1},         {"steps_simulated", 13}};
  EXPECT_EQ(values(kRepetitionKpis, distinct_run()), expected);
  EXPECT_EQ(kRepetitionKpis.front().name, "mean_aoi");  // the KpiMeans first, as the store's columns
}

TEST(RunKpis, TheLoopKpisReadTheFieldsOfTheirNames) {
  const std::map<std::string, double> expected = {
      {"mean_aoi", 1.5},   {"mean_mse", 2.5},   {"mean_nmse", 3.5}, {"mean_estimation_error_sq", 4.5},
      {"mean_lqg_cost", 5.5}, {"max_aoi", 6},   {"transmissions", 7}, {"deliveries", 8},
      {"collisions", 9},   {"link_losses", 10}, {"half_duplex_losses", 11}, {"delivery_share", 0.125}};
  EXPECT_EQ(values(kLoopKpis, distinct_loop()), expected);
}

TEST(RunKpis, CountsAreIntegersAndMeansShareAndTimesAreReal) {
  const std::set<std::string> real = {"mean_aoi", "mean_mse", "mean_nmse", "mean_estimation_error_sq",
                                      "mean_lqg_cost", "mean_poll_round_trip_ms",
                                      "max_poll_round_trip_ms", "delivery_share"};
  for (const auto& kpi : kRepetitionKpis) EXPECT_EQ(kpi.is_count(), !real.contains(std::string(kpi.name))) << kpi.name;
  for (const auto& kpi : kLoopKpis) EXPECT_EQ(kpi.is_count(), !real.contains(std::string(kpi.name))) << kpi.name;
}

TEST(RunKpis, PollTimesAreUndefinedWithoutPolls) {
  RunResult r = distinct_run();
  r.poll_round_trips = 0;
  EXPECT_TRUE(std::isnan(kpi_named(kRepetitionKpis, "mean_poll_round_trip_ms").number(r)));
  EXPECT_TRUE(std::isnan(kpi_named(kRepetitionKpis, "max_poll_round_trip_ms").number(r)));
  EXPECT_EQ(kpi_named(kRepetitionKpis, "poll_round_trips").number(r), 0.0);
}

}  // namespace
}  // namespace ncsmac::sim
