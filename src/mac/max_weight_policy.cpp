#include "ncsmac/mac/max_weight_policy.hpp"

#include <cmath>
#include <limits>

namespace ncsmac::mac {

MaxWeightPolicy::MaxWeightPolicy(RankingMetric metric) : metric_(metric) {}

double MaxWeightPolicy::log_score(const LoopView& view) const {
  constexpr double minus_infinity = -std::numeric_limits<double>::infinity();
  if (view.estimated_age <= 0) return minus_infinity;
  const RankingPolicy metric{metric_, false};
  LoopView at_age = view;
  at_age.estimated_age = view.estimated_age + 1;
  const double log_f_next = metric.log_metric(at_age);
  if (log_f_next == minus_infinity) return minus_infinity;  // a noiseless loop
  at_age.estimated_age = 1;
  const double log_f_first = metric.log_metric(at_age);
  const double next_age = static_cast<double>(view.estimated_age + 1);
  return std::log(view.reliability) + log_f_next +
         std::log(next_age - std::exp(log_f_first - log_f_next));
}

LoopId MaxWeightPolicy::select([[maybe_unused]] TimeNs now, [[maybe_unused]] std::uint64_t grant,
                               std::span<const LoopView> loops) {
  LoopArgmax argmax;
  for (const LoopView& view : loops) argmax.offer(view.loop, log_score(view));
  return argmax.best;
}

}  // namespace ncsmac::mac
