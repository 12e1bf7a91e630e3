// The policy registry: unique, findable names; every scheduled protocol's policy is
// registered; each entry builds a fresh policy of its name with the metric it takes.
#include "ncsmac/mac/policy_registry.hpp"

#include <gtest/gtest.h>

#include <set>
#include <stdexcept>
#include <string>

#include "ncsmac/mac/protocol_registry.hpp"

namespace ncsmac::mac {
namespace {

TEST(PolicyRegistry, NamesAreUniqueAndFindable) {
  std::set<std::string_view> names;
  for (const PolicyInfo& policy : registered_policies()) {
    EXPECT_TRUE(names.insert(policy.name).second) << policy.name;
    EXPECT_EQ(find_policy(policy.name), &policy);
    EXPECT_FALSE(policy.description.empty());
  }
  EXPECT_EQ(registered_policy_names(), "round_robin, max_age, mef, wifresh, pmef, whittle, max_weight, bound_rate");
  EXPECT_EQ(find_policy("lottery"), nullptr);
  EXPECT_THROW((void)make_policy("lottery"), std::invalid_argument);
}

TEST(PolicyRegistry, EveryScheduledProtocolsPolicyIsRegistered) {
  for (const ProtocolInfo& protocol : registered_protocols()) {
    if (!is_scheduled(protocol.mechanism)) continue;
    const PolicyInfo* policy = find_policy(protocol.policy);
    ASSERT_NE(policy, nullptr) << protocol.name;
  }
  // protocol.metric applies to MEF and pMEF (eqs. mef, polmef), not to RR or WiFresh.
  for (const char* name : {"mef", "pmef"}) {
    EXPECT_TRUE(find_policy(find_protocol(name)->policy)->ranks_by_metric) << name;
  }
  for (const char* name : {"round_robin", "wifresh"}) {
    EXPECT_FALSE(find_policy(find_protocol(name)->policy)->ranks_by_metric) << name;
  }
}

TEST(PolicyRegistry, EachEntryBuildsAFreshPolicyOfItsName) {
  for (const PolicyInfo& info : registered_policies()) {
    const auto a = info.make(RankingMetric::nmse);
    const auto b = info.make(RankingMetric::nmse);
    ASSERT_NE(a, nullptr);
    EXPECT_NE(a.get(), b.get());
    EXPECT_EQ(a->name(), info.name);
  }
}

// The paper's policies: eq. roundrobin, eq. mef, eq. wifresh, eq. polmef; the metric applies
// to mef and pmef only.
TEST(PolicyRegistry, ThePapersPoliciesWithTheirParameters) {
  EXPECT_EQ(make_policy("round_robin")->ranking(), std::nullopt);
  EXPECT_EQ(make_policy("max_age", RankingMetric::mse)->ranking(), mef(RankingMetric::age));
  EXPECT_EQ(make_policy("mef")->ranking(), mef());
  EXPECT_EQ(make_policy("mef", RankingMetric::mse)->ranking(), mef(RankingMetric::mse));
  EXPECT_EQ(make_policy("wifresh", RankingMetric::mse)->ranking(), wifresh());
  EXPECT_EQ(make_policy("pmef")->ranking(), pmef());
  EXPECT_EQ(make_policy("pmef", RankingMetric::age)->ranking(), pmef(RankingMetric::age));
  EXPECT_TRUE(make_policy("pmef")->needs_error_models());
  EXPECT_FALSE(make_policy("pmef", RankingMetric::age)->needs_error_models());
  EXPECT_FALSE(make_policy("max_age")->needs_error_models());
}

}  // namespace
}  // namespace ncsmac::mac
