// Round robin as a scheduling policy (eq. roundrobin): grant `grant` goes to loop
// (grant mod N) + 1, whatever the views say. On the beacon schedule the grant is the absolute
// slot index, so the order continues across frames and over skipped frames exactly as
// round_robin_schedule (mac/frame_schedule.hpp); on polling it is the poll count, so the polls
// cycle 1, 2, ..., N, 1, ... whether answered or not.
#pragma once

#include "ncsmac/mac/scheduling_policy.hpp"

namespace ncsmac::mac {

class RoundRobinPolicy final : public SchedulingPolicy {
 public:
  std::string_view name() const override { return "round_robin"; }
  bool reads_views() const override { return false; }
  // The loop at position grant mod N of `loops`; no_loop for an empty span.
  LoopId select(TimeNs now, std::uint64_t grant, std::span<const LoopView> loops) override;
};

}  // namespace ncsmac::mac
