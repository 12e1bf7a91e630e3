// The registered scheduling policies (mac/scheduling_policy.hpp), by name: what a protocol's
// `policy` (mac/protocol_registry.hpp) names and the protocol factory builds, for either
// scheduled mechanism. A new policy is one file (its class), one line in policy_registry.cpp
// and its tests.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "ncsmac/mac/ranking_policy.hpp"
#include "ncsmac/mac/scheduling_policy.hpp"

namespace ncsmac::mac {

struct PolicyInfo {
  std::string_view name;         // e.g. "pmef"
  bool ranks_by_metric;          // takes protocol.metric (nMSE, MSE, AoI or control cost)
  std::string_view description;  // one sentence, with the paper's equation
  // A fresh policy (one per gateway: a policy may keep state); `metric` is ignored unless
  // ranks_by_metric.
  std::unique_ptr<SchedulingPolicy> (*make)(RankingMetric metric);
};

std::span<const PolicyInfo> registered_policies();
// The policy named `name`, or nullptr.
const PolicyInfo* find_policy(std::string_view name);
// "round_robin, max_age, ...": the names, for error messages.
std::string registered_policy_names();
// find_policy(name)->make(metric); std::invalid_argument naming the registered policies for
// an unknown name.
std::unique_ptr<SchedulingPolicy> make_policy(std::string_view name,
                                              RankingMetric metric = RankingMetric::nmse);

}  // namespace ncsmac::mac
