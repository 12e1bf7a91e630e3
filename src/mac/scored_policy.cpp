#include "ncsmac/mac/scored_policy.hpp"

namespace ncsmac::mac {

LoopId ScoredPolicy::select([[maybe_unused]] TimeNs now, [[maybe_unused]] std::uint64_t grant,
                            std::span<const LoopView> loops) {
  LoopArgmax argmax;
  for (const LoopView& view : loops) argmax.offer(view.loop, log_score(view));
  return argmax.best;
}

double ScoredPolicy::log_metric_at(const LoopView& view, Step age) const {
  LoopView at_age = view;
  at_age.estimated_age = age;
  return RankingPolicy{metric_, false}.log_metric(at_age);
}

}  // namespace ncsmac::mac
