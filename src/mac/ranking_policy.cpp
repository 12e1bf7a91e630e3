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
    case RankingMetric::control_cost:
      return "control_cost";
  }
  return "unknown";
}

namespace {

constexpr RankingMetric kMetrics[] = {RankingMetric::nmse, RankingMetric::mse, RankingMetric::age,
                                      RankingMetric::control_cost};

}  // namespace

std::optional<RankingMetric> parse_ranking_metric(std::string_view text) {
  for (RankingMetric metric : kMetrics) {
    if (text == name(metric)) return metric;
  }
  return std::nullopt;
}

std::string ranking_metric_names() {
  std::string names;
  for (RankingMetric metric : kMetrics) {
    if (!names.empty()) names += ", ";
    names += std::string("\"") + name(metric) + "\"";
  }
  return names;
}

void RankingPolicy::throw_no_error_model(const LoopView& view) const {
  throw std::invalid_argument(std::string("RankingPolicy: metric ") + name(metric) +
                              " needs an error model for loop " + std::to_string(view.loop));
}

double RankingPolicy::log_reliability_term(const LoopView& view) const {
  return channel_aware ? std::log(view.reliability) : 0.0;
}

double RankingPolicy::log_score(const LoopView& view) const {
  const double log_f = log_metric(view);
  return channel_aware ? log_reliability_term(view) + log_f : log_f;
}

LoopId select(std::span<const LoopView> loops, const RankingPolicy& policy) {
  LoopArgmax argmax;
  for (const LoopView& view : loops) argmax.offer(view.loop, policy.log_score(view));
  return argmax.best;
}

}  // namespace ncsmac::mac
