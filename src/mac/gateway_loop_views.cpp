#include "ncsmac/mac/gateway_loop_views.hpp"

#include <stdexcept>
#include <string>

namespace ncsmac::mac {

std::vector<LoopView> gateway_loop_views(TimeNs now, const GatewayAgeTracker& ages,
                                         const ChannelReliability& reliability,
                                         const std::vector<const ErrorModel*>& error_models) {
  std::vector<LoopView> views;
  views.reserve(ages.loop_count());
  for (std::size_t i = 0; i < ages.loop_count(); ++i) {
    const auto loop = static_cast<LoopId>(i + 1);
    views.push_back({loop, ages.estimated_age(loop, now), reliability.reliability(loop, now),
                     error_models.empty() ? nullptr : error_models[i]});
  }
  return views;
}

void check_error_models(const std::vector<const ErrorModel*>& error_models,
                        std::size_t loop_count, const std::optional<RankingPolicy>& ranking,
                        const char* who) {
  const auto fail = [who](const std::string& problem) {
    throw std::invalid_argument(std::string(who) + ": " + problem);
  };
  if (error_models.size() != loop_count) {
    fail("the mse, nmse and control_cost metrics need error models");
  }
  for (const ErrorModel* model : error_models) {
    if (model == nullptr) {
      fail("the mse, nmse and control_cost metrics need an error model for every loop");
    }
    if (ranking && ranking->metric == RankingMetric::control_cost && !model->has_control_cost()) {
      fail("the control_cost metric needs error models made with the control-cost weight M");
    }
  }
}

}  // namespace ncsmac::mac
