#include "ncsmac/mac/gateway_loop_views.hpp"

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

}  // namespace ncsmac::mac
