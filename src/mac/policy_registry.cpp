#include "ncsmac/mac/policy_registry.hpp"

#include <array>
#include <stdexcept>

#include "ncsmac/mac/ranked_policy.hpp"
#include "ncsmac/mac/round_robin_policy.hpp"

namespace ncsmac::mac {
namespace {

using Made = std::unique_ptr<SchedulingPolicy>;

constexpr std::array<PolicyInfo, 5> kPolicies = {{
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
