// The KpiMeans KPIs: one per member, in the members' order, each reading the member of its
// own name, with a unit and a meaning.
#include "ncsmac/control/kpi_means.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace ncsmac {
namespace {

KpiMeans distinct_means() {
  KpiMeans m;
  m.mean_aoi = 1.5;
  m.mean_mse = 2.5;
  m.mean_nmse = 3.5;
  m.mean_estimation_error_sq = 4.5;
  m.mean_lqg_cost = 5.5;
  m.max_aoi = 6;
  return m;
}

TEST(KpiMeansKpis, EachReadsTheMemberOfItsNameInMemberOrder) {
  const KpiMeans m = distinct_means();
  const std::vector<std::pair<std::string, double>> members = {
      {"mean_aoi", m.mean_aoi},           {"mean_mse", m.mean_mse},
      {"mean_nmse", m.mean_nmse},         {"mean_estimation_error_sq", m.mean_estimation_error_sq},
      {"mean_lqg_cost", m.mean_lqg_cost}, {"max_aoi", static_cast<double>(m.max_aoi)}};
  ASSERT_EQ(kKpiMeansKpis.size(), members.size());
  for (std::size_t i = 0; i < members.size(); ++i) {
    EXPECT_EQ(kKpiMeansKpis[i].name, members[i].first);
    EXPECT_EQ(kKpiMeansKpis[i].number(m), members[i].second) << members[i].first;
  }
}

TEST(KpiMeansKpis, MeansAreRealTheLargestAgeIsACountAndEachHasAUnitAndAMeaning) {
  for (const Kpi<KpiMeans>& kpi : kKpiMeansKpis) {
    EXPECT_EQ(kpi.is_count(), kpi.name == "max_aoi") << kpi.name;
    EXPECT_FALSE(kpi.unit.empty()) << kpi.name;
    EXPECT_FALSE(kpi.meaning.empty()) << kpi.name;
  }
  EXPECT_EQ(kpi_named(kKpiMeansKpis, "mean_aoi").unit, "steps");
}

// Another record holding a KpiMeans reads it through its projection.
struct Holder {
  KpiMeans inner;
};
constexpr const KpiMeans& inner_of(const Holder& h) { return h.inner; }

TEST(KpiMeansKpis, ARecordHoldingKpiMeansReadsThemThroughItsProjection) {
  const Holder holder{distinct_means()};
  const auto& kpis = kpi_means_kpis<Holder, &inner_of>;
  for (std::size_t i = 0; i < kpis.size(); ++i) {
    EXPECT_EQ(kpis[i].name, kKpiMeansKpis[i].name);
    EXPECT_EQ(kpis[i].number(holder), kKpiMeansKpis[i].number(holder.inner));
  }
}

}  // namespace
}  // namespace ncsmac
