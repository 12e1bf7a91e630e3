#include "ncsmac/mac/policy_registry.hpp"

#include <array>
#include <stdexcept>

#include "ncsmac/mac/bound_rate_policy.hpp"
#include "ncsmac/mac/max_weight_policy.hpp"
#include "ncsmac/mac/ranked_policy.hpp"
#include "ncsmac/mac/round_robin_policy.hpp"
#include "ncsmac/mac/whittle_index_policy.hpp"

namespace ncsmac::mac {
namespace {

using Made = std::unique_ptr<SchedulingPolicy>;

constexpr std::array<PolicyInfo, 8> kPolicies = {{
    {"round_robin", false, "the loops in id order, one per grant, continuing (eq. roundrobin)",
     [](RankingMetric) -> Made { return std::make_unique<RoundRobinPolicy>(); }},
    {"max_age", false, "the largest estimated AoI, channel-unaware",
     [](RankingMetric) -> Made {
       return std::make_unique<RankedPolicy>("max_age", mef(RankingMetric::age));
     }},
    {"mef", true,
     "the largest MSE, nMSE or control cost at the estimated AoI (eq. mef, eq. normalizedMSE)",
     [](RankingMetric metric) -> Made {
       return std::make_unique<RankedPolicy>("mef", mef(metric));
     }},
    {"wifresh", false, "the largest r^ch times the estimated AoI (eq. wifresh, eq. channelrel)",
     [](RankingMetric) -> Made { return std::make_unique<RankedPolicy>("wifresh", wifresh()); }},
    {"pmef", true,
     "the largest r^ch times nMSE (or MSE, or control cost) at the estimated AoI (eq. polmef)",
     [](RankingMetric metric) -> Made {
       return std::make_unique<RankedPolicy>("pmef", pmef(metric));
     }},
    {"whittle", true,
     "the largest Whittle index of the metric (nMSE, MSE, AoI or control cost) at the "
     "estimated AoI with r^ch as success probability (Tripathi & Modiano 2019)",
     [](RankingMetric metric) -> Made { return std::make_unique<WhittleIndexPolicy>(metric); }},
    {"max_weight", true,
     "the largest r^ch times the drop of (AoI times metric) a delivery brings, "
     "r (h+1) f(h+1) - r f(1) (Kadota et al. 2018's max-weight for f = AoI)",
     [](RankingMetric metric) -> Made { return std::make_unique<MaxWeightPolicy>(metric); }},
    {"bound_rate", true,
     "the largest rate times estimated AoI, each loop's rate the lower bound's relaxed "
     "delivery rate for the metric (docs/bound.md)",
     [](RankingMetric metric) -> Made { return std::make_unique<BoundRatePolicy>(metric); }},
}};

}  // namespace

std::span<const PolicyInfo> registered_policies() {
  return kPolicies;
}

const PolicyInfo* find_policy(std::string_view name) {
  for (const PolicyInfo& info : kPolicies) {
    if (info.name == name) return &info;
  }
  return nullptr;
}

std::string registered_policy_names() {
  std::string names;
  for (const PolicyInfo& info : kPolicies) {
    if (!names.empty()) names += ", ";
    names += info.name;
  }
  return names;
}

std::unique_ptr<SchedulingPolicy> make_policy(std::string_view name, RankingMetric metric) {
  const PolicyInfo* info = find_policy(name);
  if (info == nullptr) {
    throw std::invalid_argument("unknown scheduling policy \"" + std::string(name) +
                                "\"; allowed: " + registered_policy_names());
  }
  return info->make(metric);
}

}  // namespace ncsmac::mac
