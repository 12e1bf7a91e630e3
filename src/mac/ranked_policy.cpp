#include "ncsmac/mac/ranked_policy.hpp"

#include <utility>

namespace ncsmac::mac {

RankedPolicy::RankedPolicy(std::string name, RankingPolicy ranking)
    : name_(std::move(name)), ranking_(ranking) {}

LoopId RankedPolicy::select([[maybe_unused]] TimeNs now, [[maybe_unused]] std::uint64_t grant,
                            std::span<const LoopView> loops) {
  // RankingPolicy::log_score's terms, with the channel-awareness decided once per call: the
  // same sums, so the same choice as select(loops, ranking_).
  LoopArgmax argmax;
  if (ranking_.channel_aware) {
    for (const LoopView& view : loops) {
      argmax.offer(view.loop, ranking_.log_reliability_term(view) + ranking_.log_metric(view));
    }
  } else {
    for (const LoopView& view : loops) argmax.offer(view.loop, ranking_.log_metric(view));
  }
  return argmax.best;
}

}  // namespace ncsmac::mac
