// A node of the beacon-scheduled protocols, RR and MEF (paper, "Contention-free Protocols" and
// "Synchronization"). It learns the slot grid and the frame's schedule from beacons (SlotClock)
// and sends its newest buffered update at the start of every slot scheduled for its loop; it
// never transmits in any other slot. A beacon that schedules the node in the beacon's own first
// slot makes it send at once, right after the beacon.
//
// When the beacon of the current frame was lost (the node's slot count has run past the last
// beacon's frame):
//   round_robin_loop_count = N > 0  (RR) it keeps following eq. roundrobin on its own slot
//                                   count, round_robin_loop(slot, N) (paper: "each source node
//                                   i can track the current time slot index t and thus detect
//                                   the next allocated slot");
//   round_robin_loop_count = 0      (MEF) it stays silent until the next beacon.
// A beacon without a schedule is treated like a lost one. Either way a frame's first slot is
// decided only by its own beacon (SlotClock::awaits_beacon): the GW sends it then, and a node
// whose count runs ahead of a late beacon would otherwise send while the GW does. Through a
// lost beacon RR also leaves a frame's last slot unused: its grid may lag the GW's by as much
// as the beacon it last heard was late, and a frame in that slot would then run into the next
// beacon, hide it from every other node and keep the whole network on the lagging grid.
//
// At most one data frame per slot. An update handed over after a slot's start waits for the
// node's next scheduled slot. A sent update leaves the buffer, so an empty buffer sends nothing.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>

#include "ncsmac/mac/node_mac.hpp"
#include "ncsmac/mac/time_contract.hpp"
#include "ncsmac/mac/slot_clock.hpp"
#include "ncsmac/mac/update_buffer.hpp"

namespace ncsmac::mac {

struct BeaconScheduleNodeConfig {
  std::size_t round_robin_loop_count = 0;  // N for RR's fallback through lost beacons; 0 = MEF
  QueueDiscipline queue = QueueDiscipline::lcfs;
  std::size_t fcfs_capacity = 64;  // only for QueueDiscipline::fcfs
};

class BeaconScheduleNode final : public NodeMac {
 public:
  // loop 1..max_loop_id; round_robin_loop_count 0 or ≥ loop (std::invalid_argument).
  explicit BeaconScheduleNode(LoopId loop, BeaconScheduleNodeConfig config = {});

  bool handle_update(TimeNs now, const Data& update, MacActions& out) override;
  // With the LCFS buffer the calls that return false are counted and the last of them buffered
  // at once (quiet_samples finds them); an FCFS buffer takes them one by one.
  std::uint32_t handle_updates(TimeNs first, DurationNs period, std::uint32_t count, Data& update,
                               MacActions& out) override;
  // Beacons from the GW re-synchronise the clock; every other frame is ignored, a beacon with a
  // slot duration of 0 rejected.
  void handle_frame(TimeNs now, const Frame& frame, MacActions& out) override;
  // A beacon with a schedule that does not name the loop: MEF stays silent until the next
  // beacon (no time limit); RR first acts in the first slot past the schedule that eq.
  // roundrobin may give it (no frame's first or last, is_mine), or never when the frame has
  // fewer than 3 slots. The beacon resets the clock and the walk, so it supersedes every
  // earlier one.
  std::optional<TimeNs> unnamed_quiet_until(TimeNs now, const Frame& frame) const override;
  // At now ≥ next_wakeup(): decides the slot that contains `now` (a late call skips the slots
  // in between). An early call does nothing.
  void handle_timer(TimeNs now, MacActions& out) override;
  // The start of the next slot scheduled for this loop (by the last beacon, or for RR by eq.
  // roundrobin beyond that beacon's frame); nullopt before the first beacon, and for MEF when the
  // last beacon's frame holds no further slot for this loop.
  std::optional<TimeNs> next_wakeup() const override { return next_wakeup_; }
  LoopId loop() const override { return loop_; }

  const SlotClock& slot_clock() const { return clock_; }
  const UpdateBuffer& buffer() const { return buffer_; }

 private:
  CallTimeCheck time_;  // now never decreases between calls (mac/time_contract.hpp)
  // Whether `slot` is this loop's, by the last beacon's schedule or the RR fallback; nullopt
  // when the node cannot know (MEF outside the last beacon's frame).
  std::optional<bool> is_mine(std::uint64_t slot) const;
  // How many of `count` samples every `period` from `first` handle_update answers with false:
  // those within the last walk's validity (an interval of time) or at or after a due wakeup
  // (every time from it on), neither of which such a call changes.
  [[gnu::always_inline]] std::uint32_t quiet_samples(TimeNs first, DurationNs period,
                                                     std::uint32_t count) const;
  // Decides slot `slot` (which has started): sends if it is this loop's.
  void decide(std::uint64_t slot, MacActions& out);
  // Not inlined: handle_update calls it only when a sample passed the walk's slot, and inlined
  // it would make every sample save and restore the registers the walk needs.
  [[gnu::noinline]] void update_wakeup(TimeNs now);

  // The members a sample touches come first (handle_update: the walk's check and the buffer's
  // head), right after NodeMac's stats_ whose first fields a sample counts in, so that most
  // samples read and write few cache lines.
  LoopId loop_;
  // The last walk of update_wakeup: it started at slot walk_start_ and ended at walk_end_ (the
  // slot it found, or where it learnt that it cannot know), judging every slot between as not
  // this loop's. While the clock and decided_through_ stay unchanged, a walk starting in
  // [walk_start_, walk_end_] ends the same way, so next_wakeup_ stands.
  bool walk_valid_ = false;
  TimeNs walk_made_at_ = 0;
  // clock_.slot_start(walk_end_); a walk that found the node cannot know (before the first
  // beacon, MEF past the beacon's frame) ends at every later slot, valid until a beacon.
  TimeNs walk_end_start_ = 0;
  UpdateBuffer buffer_;
  BeaconScheduleNodeConfig config_;
  SlotClock clock_;
  std::optional<std::uint64_t> decided_through_;  // the last slot decided with knowledge
  std::optional<TimeNs> next_wakeup_;
  std::uint64_t walk_start_ = 0;
  std::uint64_t walk_end_ = 0;
  std::uint16_t next_sequence_ = 0;
};

}  // namespace ncsmac::mac
