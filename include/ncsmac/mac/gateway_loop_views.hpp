// What a gateway knows of each loop at `now`, as the plain values a SchedulingPolicy selects from:
// the estimated AoI Δ̃ (GatewayAgeTracker), the channel reliability r (ChannelReliability,
// eq. channelrel) and the loop's error model. Shared by the beacon-schedule and polling
// gateways, so both mechanisms feed every policy the same view.
#pragma once

#include <optional>
#include <vector>

#include "ncsmac/control/error_model.hpp"
#include "ncsmac/mac/channel_reliability.hpp"
#include "ncsmac/mac/gateway_age_tracker.hpp"
#include "ncsmac/mac/loop_view.hpp"
#include "ncsmac/mac/ranking_policy.hpp"

namespace ncsmac::mac {

// One view per loop 1..ages.loop_count(); error_models is empty or has one entry per loop.
std::vector<LoopView> gateway_loop_views(TimeNs now, const GatewayAgeTracker& ages,
                                         const ChannelReliability& reliability,
                                         const std::vector<const ErrorModel*>& error_models);

// What both gateways require of their error models when the policy needs them: one per loop,
// none null, and, when the policy ranks by control_cost, each made with the control-cost
// weight. std::invalid_argument("<who>: ...") otherwise.
void check_error_models(const std::vector<const ErrorModel*>& error_models,
                        std::size_t loop_count, const std::optional<RankingPolicy>& ranking,
                        const char* who);

}  // namespace ncsmac::mac
