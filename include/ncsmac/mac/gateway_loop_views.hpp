// What a gateway knows of each loop at `now`, as the plain values a SchedulingPolicy selects from:
// the estimated AoI Δ̃ (GatewayAgeTracker), the channel reliability r (ChannelReliability,
// eq. channelrel) and the loop's error model. Shared by the beacon-schedule and polling
// gateways, so both mechanisms feed every policy the same view.
#pragma once

#include <vector>

#include "ncsmac/control/error_model.hpp"
#include "ncsmac/mac/channel_reliability.hpp"
#include "ncsmac/mac/gateway_age_tracker.hpp"
#include "ncsmac/mac/loop_view.hpp"

namespace ncsmac::mac {

// One view per loop 1..ages.loop_count(); error_models is empty or has one entry per loop.
std::vector<LoopView> gateway_loop_views(TimeNs now, const GatewayAgeTracker& ages,
                                         const ChannelReliability& reliability,
                                         const std::vector<const ErrorModel*>& error_models);

}  // namespace ncsmac::mac
