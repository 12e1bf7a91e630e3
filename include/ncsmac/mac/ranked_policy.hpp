// The ranking family of scheduling policies: grant the loop of largest r^a·f(Δ̃) (a = 1 when
// channel-aware, else 0), with f = Δ, MSE or nMSE (mac/ranking_policy.hpp). Registered as
//   wifresh   {age, channel-aware}        eq. wifresh
//   mef       {metric, channel-unaware}   eq. mef
//   pmef      {metric, channel-aware}     eq. polmef
//   max_age   {age, channel-unaware}      the oldest estimated update first
// Stateless: it ignores `now`, `grant` and the feedback, and says so through ranking(), so
// the polling gateway ranks it with its cached scorer, proven equal to select() by
// tests/mac/polling_gateway_test.cpp.
#pragma once

#include <string>

#include "ncsmac/mac/scheduling_policy.hpp"

namespace ncsmac::mac {

class RankedPolicy final : public SchedulingPolicy {
 public:
  RankedPolicy(std::string name, RankingPolicy ranking);

  std::string_view name() const override { return name_; }
  bool needs_error_models() const override { return ranking_.metric != RankingMetric::age; }
  // select(loops, ranking) of mac/ranking_policy.hpp.
  LoopId select(TimeNs now, std::uint64_t grant, std::span<const LoopView> loops) override;
  std::optional<RankingPolicy> ranking() const override { return ranking_; }

 private:
  std::string name_;
  RankingPolicy ranking_;
};

}  // namespace ncsmac::mac
