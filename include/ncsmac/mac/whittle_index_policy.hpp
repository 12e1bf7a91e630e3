// The Whittle index policy (beyond the paper; Kadota et al. 2018 for f(Δ) = Δ, Tripathi &
// Modiano 2019 for a general age penalty): grant the loop of largest
//   W_i(Δ̃_i) = p_i · [ p_i · Δ̃_i · T_i(Δ̃_i + 1) − S_i(Δ̃_i) ],
//   S_i(h) = Σ_{k=1..h} f_i(k),   T_i(h+1) = Σ_{j≥0} (1 − p_i)^j f_i(h + 1 + j),
// the formula of theory::whittle_index (include/ncsmac/theory/aoi_formulas.hpp), with
//   f_i   the ranking metric of the loop's error model: Δ, MSE(Δ) (eq. MSEage), nMSE(Δ)
//         (eq. normalizedMSE) or the control cost tr(M Σ(Δ)) (mac/ranking_policy.hpp);
//   p_i   the gateway's channel estimate r_i^ch (eq. channelrel), capped at 1 (the estimate
//         exceeds 1 briefly when a poll has left its window before its answer);
//   Δ̃_i  the estimated AoI in sampling periods: the formula counts one attempt per period,
//         which is exactly the beacon schedule's one slot per 10 ms period and an
//         approximation for polling, where several polls fall in one period.
// Δ̃ = 0 gives W = 0 (nothing to gain), compared as −infinity like a zero score elsewhere.
//
// The index is finite only while (1 − p)·(growth factor of f) < 1; for an unstable loop f
// grows like ρ(A)^{2Δ}, so a low estimate p (a Gilbert–Elliott burst) makes T diverge. An
// infinite index would then give such a loop every grant for as long as its estimate stays
// low, the opposite of what pMEF and WiFresh do with a bad channel; instead p is raised
// halfway to 1 (p ← (1 + p)/2) until the series converges, which at p = 1 it always does.
//
// Scores are compared as logarithms: the index is computed for f / f(Δ̃) (values near 1 even
// where MSE(Δ) overflows a double) and ln f(Δ̃) added back. Ranked as every ScoredPolicy
// (mac/scored_policy.hpp).
#pragma once

#include "ncsmac/mac/scored_policy.hpp"

namespace ncsmac::mac {

class WhittleIndexPolicy final : public ScoredPolicy {
 public:
  explicit WhittleIndexPolicy(RankingMetric metric) : ScoredPolicy(metric) {}

  std::string_view name() const override { return "whittle"; }
  // ln W(Δ̃) of one view.
  double log_score(const LoopView& view) const override;
};

}  // namespace ncsmac::mac
