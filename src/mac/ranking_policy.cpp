#include "ncsmac/mac/ranking_policy.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace ncsmac::mac {

const char* name(RankingMetric metric) {
  switch (metric) {
    case RankingMetric::age:
      return "age";
    case RankingMetric::mse:
      return "mse";
    case RankingMetric::nmse:
      return "nmse";
  }
  return "unknown";
}

double RankingPolicy::log_score(const LoopView& view) const {
  double log_f = 0.0;
  switch (metric) {
    case RankingMetric::age:
      log_f = view.estimated_age > 0 ? std::log(static_cast<double>(view.estimated_age))
                                     : -std::numeric_limits<double>::infinity();
      break;
    case RankingMetric::mse:
    case RankingMetric::nmse:
      if (view.error_model == nullptr) {
        throw std::invalid_argument(std::string("RankingPolicy: metric ") + name(metric) +
                                    " needs an error model for loop " + std::to_string(view.loop));
      }
      log_f = metric == RankingMetric::mse ? view.error_model->log_mse(view.estimated_age)
                                           : view.error_model->log_nmse(view.estimated_age);
      break;
  }
  return channel_aware ? std::log(view.reliability) + log_f : log_f;
}

LoopId select(std::span<const LoopView> loops, const RankingPolicy& policy) {
  LoopId best = no_loop;
  double best_score = 0.0;
  for (const LoopView& view : loops) {
    double score = policy.log_score(view);
    if (std::isnan(score)) score = -std::numeric_limits<double>::infinity();  // never preferred
    const bool better =
        best == no_loop || score > best_score || (score == best_score && view.loop < best);
    if (better) {
      best = view.loop;
      best_score = score;
    }
  }
  return best;
}

}  // namespace ncsmac::mac
