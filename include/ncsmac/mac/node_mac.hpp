// The node side of a MAC protocol: the radio of one loop. Sans-I/O: it never reads a clock,
// opens a socket or sleeps; every entry point gets the current time, randomness comes from the
// RandomStream it was built with, and it answers through MacActions. A runtime calls
//   handle_update  when the plant hands it a new status update (paper: every T_s),
//   handle_frame   for every frame its radio decoded (any destination: the machine filters),
//   handle_timer   when now ≥ next_wakeup(),
// and after each call re-reads next_wakeup() — except after a handle_update that returned
// false, which promises that the call left next_wakeup() unchanged and asked for nothing (the
// common case of a sample that only replaces the buffered update: a runtime may skip the
// re-read, the per-sample cost that matters when N loops sample every T_s).
// What the machine did is counted in stats() (mac/mac_stats.hpp), for the runtime to read.
//
// Time contract (mac/time_contract.hpp): `now` never decreases between calls into one machine;
// many calls at the same `now` are fine. A call with an earlier `now` throws std::logic_error
// naming the machine, the call and both times, before the machine changes anything. A runtime
// may call handle_timer late (the machine acts on the slot that contains `now` and skips the
// ones it missed) or early (the call does nothing). Until the runtime calls handle_timer,
// next_wakeup() may stay at a time that already passed; after any other call it is that
// unchanged overdue time, nullopt, or ≥ now, and after handle_timer(now) it is nullopt or > now.
#pragma once

#include <cstdint>
#include <optional>

#include "ncsmac/core/time.hpp"
#include "ncsmac/mac/mac_actions.hpp"
#include "ncsmac/mac/mac_stats.hpp"

namespace ncsmac::mac {

class NodeMac {
 public:
  virtual ~NodeMac() = default;

  // Returns false only if next_wakeup() is the same as before the call and nothing was added
  // to `out`; true when either may have changed.
  virtual bool handle_update(TimeNs now, const Data& update, MacActions& out) = 0;
  // `count` samples of the loop, taken every `period` (> 0) from `first` with nothing else
  // between them: handle_update(first, update), then at first + period with update's
  // update_sequence and generation_step one more, and so on, until a call returns true.
  // Returns how many calls returned false before it (count when none did); `update` is then
  // the last sample handled, the one whose call returned true if any. A machine may override
  // it with what those calls do in one go: a runtime that hands a node the samples it missed
  // (sim/simulator.cpp's MAC pass) then pays per run of samples, not per sample.
  virtual std::uint32_t handle_updates(TimeNs first, DurationNs period, std::uint32_t count,
                                       Data& update, MacActions& out) {
    TimeNs at = first;
    for (std::uint32_t quiet = 0; quiet < count; ++quiet, at += period) {
      if (quiet > 0) {
        ++update.update_sequence;
        ++update.generation_step;
      }
      if (handle_update(at, update, out)) return quiet;
    }
    return count;
  }
  virtual void handle_frame(TimeNs now, const Frame& frame, MacActions& out) = 0;
  // For a runtime that hands a broadcast frame at first only to the nodes it names (the
  // simulator's MAC pass hands a beacon to the loops its schedule names, sim/simulator.cpp).
  // A time t > now promises, for every node of this machine's kind whatever its loop and
  // state, when `frame` names slots and none for the node's loop:
  //   - handle_frame(now, frame) asks for nothing;
  //   - after it, the node wants no wakeup before t, and samples ask for nothing;
  //   - a frame handed after it and before t leaves the node as if `frame` had only been
  //     counted (count_superseded_frames(1)) — with any samples in between handed before or
  //     after `frame`, alike.
  // So such a node may be handed only the last of a run of them, each arriving before the
  // previous one's t. nullopt (the default): no promise, the node takes every frame.
  virtual std::optional<TimeNs> unnamed_quiet_until(TimeNs now, const Frame& frame) const {
    (void)now;
    (void)frame;
    return std::nullopt;
  }
  // Counts `count` frames received and superseded unhandled (unnamed_quiet_until).
  void count_superseded_frames(std::uint64_t count) { stats_.frames_received += count; }
  virtual void handle_timer(TimeNs now, MacActions& out) = 0;
  // The earliest time the machine wants handle_timer, or nullopt for none. Non-decreasing
  // between calls that do not change the machine's state ("deadlines move forward").
  virtual std::optional<TimeNs> next_wakeup() const = 0;

  virtual LoopId loop() const = 0;

  // Counters since construction; the machine keeps them, a runtime only reads them.
  const MacStats& stats() const { return stats_; }

 protected:
  MacStats stats_;
};

}  // namespace ncsmac::mac
