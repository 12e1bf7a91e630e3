#include "ncsmac/mac/max_weight_policy.hpp"

#include <cmath>
#include <limits>

namespace ncsmac::mac {

double MaxWeightPolicy::log_score(const LoopView& view) const {
  constexpr double minus_infinity = -std::numeric_limits<double>::infinity();
  if (view.estimated_age <= 0) return minus_infinity;
  const double log_f_next = log_metric_at(view, view.estimated_age + 1);
  if (log_f_next == minus_infinity) return minus_infinity;  // a noiseless loop
  const double log_f_first = log_metric_at(view, 1);
  const double next_age = static_cast<double>(view.estimated_age + 1);
  return std::log(view.reliability) + log_f_next +
         std::log(next_age - std::exp(log_f_first - log_f_next));
}

}  // namespace ncsmac::mac
