// Which loop a scheduled mechanism grants next (paper section "MAC Protocols for Real-time
// NCSs"), as an interface every scheduled mechanism takes: the beacon schedule asks it once per
// slot of a frame, over the views predicted for that slot (mac/frame_schedule.hpp), the polling
// gateway once per poll, over the views at the poll's time. A policy ranks or selects from
// plain per-loop values (LoopView: Δ̃, r^ch, the error model) and hears what came of its
// choices through the feedback hooks, so a policy that learns (its own estimates, its own
// order) keeps its state here rather than in a mechanism. Built-in policies and their names:
// mac/policy_registry.hpp.
//
// Contract of select(): a loop id of the span, or no_loop for an empty span; deterministic in
// its arguments and the feedback heard so far; a policy that ranks by a score breaks ties to
// the lowest loop id and never prefers a NaN score (LoopArgmax, mac/ranking_policy.hpp).
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "ncsmac/core/time.hpp"
#include "ncsmac/mac/frame.hpp"
#include "ncsmac/mac/loop_view.hpp"
#include "ncsmac/mac/ranking_policy.hpp"

namespace ncsmac::mac {

class SchedulingPolicy {
 public:
  virtual ~SchedulingPolicy() = default;

  // The registered name, e.g. "pmef" (mac/policy_registry.hpp).
  virtual std::string_view name() const = 0;
  // Whether select() reads LoopView::error_model (the views then carry one for every loop).
  virtual bool needs_error_models() const { return false; }

  // The loop to grant. `grant` numbers the grants: the absolute slot index for the beacon
  // schedule (slots from 0, continuing across frames and over skipped frames), the number of
  // polls sent before this one for polling. `loops` holds loops 1..N in id order.
  virtual LoopId select(TimeNs now, std::uint64_t grant, std::span<const LoopView> loops) = 0;

  // false when select() reads of `loops` only their ids and count (round robin): a mechanism
  // may then pass views whose other fields are left at their defaults, and skip predicting.
  virtual bool reads_views() const { return true; }

  // The r^a·f(Δ̃) parameters when select() is exactly select(loops, ranking) of
  // mac/ranking_policy.hpp and ignores `now`, `grant` and the feedback: a mechanism may then
  // compute the same choice with its own cached scorer (PollingGateway does) instead of
  // building the views. nullopt for every other policy.
  virtual std::optional<RankingPolicy> ranking() const { return std::nullopt; }

  // Feedback, in the order the mechanism sees the events.
  // Polling: a poll to `loop` went out (after select() chose it).
  virtual void on_poll_sent([[maybe_unused]] TimeNs now, [[maybe_unused]] LoopId loop) {}
  // Polling: the outstanding poll to `loop` was answered by a data frame.
  virtual void on_poll_answered([[maybe_unused]] TimeNs now, [[maybe_unused]] LoopId loop) {}
  // Polling: the outstanding poll to `loop` was given up at its deadline.
  virtual void on_poll_timed_out([[maybe_unused]] TimeNs now, [[maybe_unused]] LoopId loop) {}
  // Both: a data frame of `loop` (1..N) reached the gateway and was delivered, fresh or not.
  virtual void on_update_delivered([[maybe_unused]] TimeNs now, [[maybe_unused]] LoopId loop) {}
  // Beacon schedule: the beacon of the frame whose first slot is `first_slot` went out with
  // `schedule` (one loop per slot).
  virtual void on_schedule_broadcast([[maybe_unused]] TimeNs now,
                                     [[maybe_unused]] std::uint64_t first_slot,
                                     [[maybe_unused]] std::span<const LoopId> schedule) {}
};

}  // namespace ncsmac::mac
