// The bound-rate policy (beyond the paper; docs/bound.md): the scheduling lower bound's
// relaxation gives every loop an optimal long-run delivery rate x_i (theory::
// scheduling_lower_bound's delivery_rates), and a schedule that served loop i at gaps of
// ⌊1/x_i⌋ and ⌈1/x_i⌉ periods, alternating so that the mean gap is 1/x_i, would pay exactly
// the bound. This policy grants the loop that is furthest through its period:
//   score_i = x_i · Δ̃_i,
// the number of its periods 1/x_i that have passed since its last delivery as the gateway
// estimates it (Δ̃_i in sampling periods). A loop whose attempt fails keeps its age growing and
// so its priority, which is how its attempts exceed its deliveries by 1/q_i. For identical
// loops (every x_i = 1/N) the order is round robin's, which is optimal there.
//
// The rates are computed from the views, once the policy sees the network: the metric f of
// protocol.metric (AoI, MSE, nMSE or the control cost, mac/ranking_policy.hpp; the LQG cost's
// rates are the control cost's, the two differ by a constant), each loop's error model and its
// channel estimate r^ch (capped at 1) as success probability, one attempt per grant. Loops that
// share an error model and an estimate share one table (BoundLoop::copies). Tables start at
// 8N + 64 ages and double, up to 2^16, while a loop whose table is not cut by an overflow gets
// no rate at all. The rates are computed again when the loop count changes, or when some
// loop's estimate has moved by more than 10 % from the one they were made with (checked at
// most once per N grants), so a lossy link is given the attempts its rate needs.
//
// A loop the relaxation never serves (rate 0: its metric grows so slowly that serving others
// always pays more; the easy loops beside hard ones at N ≥ 100) scores −infinity and is granted
// only when every loop does (ties to the lowest id, as every policy, mac/ranking_policy.hpp).
// Scores are compared as logarithms, ln x_i + ln Δ̃_i; Δ̃ = 0 scores −infinity.
#pragma once

#include <cstdint>
#include <vector>

#include "ncsmac/mac/scheduling_policy.hpp"

namespace ncsmac::mac {

class BoundRatePolicy final : public SchedulingPolicy {
 public:
  explicit BoundRatePolicy(RankingMetric metric) : metric_(metric) {}

  std::string_view name() const override { return "bound_rate"; }
  bool needs_error_models() const override { return metric_ != RankingMetric::age; }
  LoopId select(TimeNs now, std::uint64_t grant, std::span<const LoopView> loops) override;

  // The rate x_i of each loop of the last views seen, in their order (empty before select()).
  const std::vector<double>& delivery_rates() const { return rates_; }

 private:
  void compute_rates(std::span<const LoopView> loops);
  bool estimates_moved(std::span<const LoopView> loops) const;

  RankingMetric metric_;
  std::vector<double> rates_;            // x_i by position in the views
  std::vector<double> log_rates_;        // ln x_i (−infinity for 0)
  std::vector<double> reliabilities_;    // the min(r^ch, 1) the rates were made with
  std::uint64_t next_check_grant_ = 0;   // when to look at the estimates again
};

}  // namespace ncsmac::mac
