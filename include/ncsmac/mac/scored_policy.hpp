// A scheduling policy that grants the loop of largest score, each loop's score a function of its
// view alone and of the ranking metric f (mac/ranking_policy.hpp) it was made with: the shape of
// the index policies beyond the paper (mac/whittle_index_policy.hpp, mac/max_weight_policy.hpp).
// Scores are logarithms (−infinity for nothing to gain), compared by LoopArgmax: ties to the
// lowest loop id, NaN never preferred. Stateless: `now`, `grant` and the feedback are ignored.
#pragma once

#include "ncsmac/mac/scheduling_policy.hpp"

namespace ncsmac::mac {

class ScoredPolicy : public SchedulingPolicy {
 public:
  explicit ScoredPolicy(RankingMetric metric) : metric_(metric) {}

  bool needs_error_models() const override { return metric_ != RankingMetric::age; }
  LoopId select(TimeNs now, std::uint64_t grant, std::span<const LoopView> loops) override;

  // ln score of one view as select() ranks it; the errors of RankingPolicy::log_metric (no
  // error model, no control-cost weight).
  virtual double log_score(const LoopView& view) const = 0;

 protected:
  // ln f(age) for the loop of `view`: RankingPolicy::log_metric at another age.
  double log_metric_at(const LoopView& view, Step age) const;
  RankingMetric metric() const { return metric_; }

 private:
  RankingMetric metric_;
};

}  // namespace ncsmac::mac
