// The GW's estimate Δ̃_i(t) of each loop's AoI (paper, subsection "WiFresh": "the GW is obliged
// to estimate the AoI remotely by tracking the elapsed sampling periods since the latest
// reception"). The GW does not know the plants' sampling instants, so it counts whole sampling
// periods T_s since the freshest update arrived:
//   Δ̃_i(t) = 1 + floor((t − t_i) / T_s),
// where t_i is the arrival time of the update with the largest generation step ν received so
// far. Right after a fresh reception Δ̃ = 1 (the paper's AoI is ≥ 1 since ν(t) < t). Before
// any reception t_i = 0, the experiment's start, where the controller knows x[0] (paper, Fig.
// "AoI": Δ[1] = 1, ν(1) = 0). An update that is not fresher than the freshest one (the same or
// an older ν, e.g. a polled node answering twice with one sample) changes nothing.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "ncsmac/core/step.hpp"
#include "ncsmac/core/time.hpp"
#include "ncsmac/mac/frame.hpp"

namespace ncsmac::mac {

class GatewayAgeTracker {
 public:
  // Loops 1..loop_count (1..max_loop_id), all with the sampling period T_s > 0
  // (std::invalid_argument).
  GatewayAgeTracker(std::size_t loop_count, DurationNs sample_period);
  // Loop i + 1 with its own period sample_periods[i] (each > 0, at most max_loop_id loops;
  // std::invalid_argument naming the loop).
  explicit GatewayAgeTracker(const std::vector<DurationNs>& sample_periods);

  // An update of `loop` generated at step ν = generation_step arrived at `now`. Returns true
  // when it is fresher than every earlier one (and so restarts the count). Throws
  // std::out_of_range for a loop outside 1..loop_count.
  bool on_data(TimeNs now, LoopId loop, Step generation_step) {
    Entry& e = entries_[index(loop)];
    if (e.has_step && generation_step <= e.freshest_step) return false;
    e.has_step = true;
    e.freshest_step = generation_step;
    e.freshest_arrival = now;
    return true;
  }

  // Δ̃ at `now`, in the loop's sampling periods, ≥ 1 for now ≥ t_i (clamped to 1 before
  // t_i). Throws std::out_of_range for a loop outside 1..loop_count.
  Step estimated_age(LoopId loop, TimeNs now) const {
    const Entry& e = entries_[index(loop)];
    if (now < e.freshest_arrival) return 1;
    return 1 + (now - e.freshest_arrival) / e.sample_period;
  }

  // ν of the freshest update received, nullopt before the first one.
  std::optional<Step> freshest_generation_step(LoopId loop) const {
    const Entry& e = entries_[index(loop)];
    return e.has_step ? std::optional<Step>(e.freshest_step) : std::nullopt;
  }
  // t_i: when the freshest update arrived (0 before the first one).
  TimeNs freshest_arrival(LoopId loop) const { return entries_[index(loop)].freshest_arrival; }

  std::size_t loop_count() const { return entries_.size(); }
  // T_i: the loop's sampling period, the unit of its Δ̃.
  DurationNs sample_period(LoopId loop) const { return entries_[index(loop)].sample_period; }

 private:
  struct Entry {
    Step freshest_step = 0;  // ν of the freshest update, when has_step
    TimeNs freshest_arrival = 0;
    DurationNs sample_period = 0;  // T_i
    bool has_step = false;
  };
  // loop − 1, or std::out_of_range.
  std::size_t index(LoopId loop) const {
    if (loop == no_loop || loop > entries_.size()) throw_out_of_range(loop);
    return static_cast<std::size_t>(loop) - 1;
  }
  [[noreturn]] void throw_out_of_range(LoopId loop) const;

  std::vector<Entry> entries_;  // index loop − 1
};

}  // namespace ncsmac::mac
