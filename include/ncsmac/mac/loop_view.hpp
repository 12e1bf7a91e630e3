// What a scheduling policy sees of one loop (mac/scheduling_policy.hpp): plain values a gateway
// derives from its trackers (mac/gateway_loop_views.hpp), or predicts for a later slot.
#pragma once

#include "ncsmac/control/error_model.hpp"
#include "ncsmac/core/step.hpp"
#include "ncsmac/mac/frame.hpp"

namespace ncsmac::mac {

struct LoopView {
  LoopId loop = no_loop;
  Step estimated_age = 1;                   // Δ̃, in sampling periods, ≥ 0
  double reliability = 1.0;                 // r^ch (eq. channelrel), > 0
  const ErrorModel* error_model = nullptr;  // required by the mse, nmse, control_cost metrics
};

}  // namespace ncsmac::mac
