// The max-weight policy (beyond the paper; Kadota et al. 2018, "Scheduling policies for
// minimizing age of information in broadcast wireless networks", section on Max-Weight):
// grant the loop that most reduces the expected one-period drift of the Lyapunov function
// V = Σ_i G_i(Δ_i) with G_i(Δ) = Δ · f_i(Δ). Serving loop i succeeds with probability p_i and
// then leaves its age at 1 next period instead of Δ̃_i + 1, so the exact form ranked is
//   score_i = p_i · [ (Δ̃_i + 1) · f_i(Δ̃_i + 1) − f_i(1) ],
// which for f(Δ) = Δ is Kadota's p_i · Δ̃_i (Δ̃_i + 2) with unit weights (the loop's weight is
// in its metric: nMSE, MSE or the control cost tr(M Σ(Δ)), mac/ranking_policy.hpp). p_i is the
// gateway's channel estimate r_i^ch (eq. channelrel) as pMEF uses it; Δ̃_i is in sampling
// periods. Δ̃ = 0 scores 0. Compared as logarithms (overflow-free, as mac/ranking_policy.hpp):
//   ln score = ln p + ln f(Δ̃+1) + ln((Δ̃+1) − f(1)/f(Δ̃+1)).
// Ranked as every ScoredPolicy (mac/scored_policy.hpp).
#pragma once

#include "ncsmac/mac/scored_policy.hpp"

namespace ncsmac::mac {

class MaxWeightPolicy final : public ScoredPolicy {
 public:
  explicit MaxWeightPolicy(RankingMetric metric) : ScoredPolicy(metric) {}

  std::string_view name() const override { return "max_weight"; }
  double log_score(const LoopView& view) const override;
};

}  // namespace ncsmac::mac
