// The ranking family's choice (mac/ranking_policy.hpp: the first loop of largest
// log r + log f(Δ̃), eq. mef / polmef / wifresh) without scoring every loop: O(G + log N) per
// decision, G the number of groups below, instead of the scan's O(N).
//
// Loops that share everything but their age — the log f table (the age metric, or one error
// model), the sampling period T_i and the value of log r (the double, as the scan adds it) —
// form a group. Inside a group Δ̃ = 1 + floor((t − t_i)/T_i) is non-increasing in the arrival
// t_i, so when log f is non-decreasing in Δ (checked on the table, entry by entry) the group's
// largest score is that of its earliest arrival, its head. Equal scores inside a group are
// the loops whose Δ̃ lies on the head's plateau of log r + log f (equal ages from different
// arrivals, log f saturating in floating point, or unequal log f whose sums with log r round
// to one double): a prefix of the arrival order, whose lowest loop id
// an augmented search tree (a treap per group keyed by (t_i, loop), each node holding its
// subtree's lowest loop) gives in O(log N). Across groups the largest score wins, ties to
// the lowest loop id: the scan's rule, bit for bit.
//
// log r (eq. channelrel) changes when a poll or an answer is counted and when an event leaves
// the window: a heap of those times moves the loops between groups when they are due.
//
// G in the paper's scenarios: the number of distinct (class, log r) pairs — one per class
// without losses, a few tens with the lab's losses at large N (a loop is polled a few times
// per window, so (RX^D, TX^P) takes few values); up to N when every loop has its own
// model or its own counts (N = 15 on the lab preset), where the gateways scan instead.
//
// Protocol logic: no clock, no randomness (the treap's priorities are a hash of the loop).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <queue>
#include <unordered_map>
#include <utility>
#include <vector>

#include "ncsmac/control/error_model.hpp"
#include "ncsmac/core/step.hpp"
#include "ncsmac/core/time.hpp"
#include "ncsmac/mac/channel_reliability.hpp"
#include "ncsmac/mac/frame.hpp"
#include "ncsmac/mac/gateway_age_tracker.hpp"
#include "ncsmac/mac/ranking_policy.hpp"

namespace ncsmac::mac {

class GroupedRankingIndex {
 public:
  // The loops of `ages` (their periods; t_i = their freshest arrivals now), ranked by
  // `ranking`; error_models: one per loop (index loop − 1) for the error metrics, ignored for
  // the age metric. The models must outlive the index.
  GroupedRankingIndex(RankingPolicy ranking, const GatewayAgeTracker& ages,
                      const std::vector<const ErrorModel*>& error_models);

  // t_i of `loop` is now `arrival` (a fresher update; or, for a frame schedule's prediction,
  // any time, and back again).
  void set_arrival(LoopId loop, TimeNs arrival);
  TimeNs arrival(LoopId loop) const { return loops_[loop - 1U].arrival; }
  // TX^P or RX^D of `loop` changed: its log r is read again at the next refresh.
  void reliability_changed(LoopId loop);
  // Reads log r again from the window at `now` for the loops whose counts changed or whose
  // window lost an event by `now` (non-decreasing `now`, as ChannelReliability requires).
  void refresh_reliability(TimeNs now, const ChannelReliability& reliability);

  // The first loop of largest score at time `at`, with Δ̃ at `at` and log r as last
  // refreshed; no_loop when the index cannot tell exactly (a group's head at an age beyond
  // the tables or where log f decreases): then the caller scans.
  LoopId best(TimeNs at);

  // Groups that hold a loop now.
  std::size_t group_count() const { return active_.size(); }
  // Whether a decision here costs less than the gateways' scan of every loop: with at most one
  // group per scan_loops_per_group loops (measured on pMEF and MEF, bench/README.md, issue 17,
  // session of 2026-12-24; with more groups the scan is cheaper).
  static constexpr std::size_t scan_loops_per_group = 4;
  bool beats_scan() const { return group_count() * scan_loops_per_group <= loops_.size(); }

 private:
  static constexpr std::uint32_t nil = std::numeric_limits<std::uint32_t>::max();
  static constexpr TimeNs stale = std::numeric_limits<TimeNs>::min();

  struct Loop {
    TimeNs arrival = 0;                // t_i, the key with the loop's index
    TimeNs reliability_until = stale;  // log r is valid for now < reliability_until
    double log_r = 0.0;
    std::uint32_t left = nil, right = nil;  // the group's treap
    std::uint32_t priority = 0;             // a hash of the index: a max-heap order
    std::uint32_t lowest = 0;               // the lowest index in the subtree
    std::uint32_t group = nil;
  };
  // log f(Δ) by Δ of one table (Δ = 0 first), grown on demand, and up to which Δ it is
  // non-decreasing from Δ = 1.
  struct Table {
    const ErrorModel* model = nullptr;  // nullptr: the age metric
    std::vector<double> log_f;
    Step monotone_below = 0;  // log f non-decreasing over 1..monotone_below − 1
  };
  struct Group {
    std::size_t table = 0;
    DurationNs period = 0;
    double log_r = 0.0;
    std::uint32_t root = nil;
    std::uint32_t head = nil;   // the earliest arrival, nil when empty
    std::size_t active_at = 0;  // its place in active_ while non-empty
  };
  struct GroupKey {
    std::size_t table;
    DurationNs period;
    std::uint64_t log_r_bits;
    friend bool operator==(const GroupKey&, const GroupKey&) = default;
  };
  struct GroupKeyHash {
    std::size_t operator()(const GroupKey& key) const;
  };

  bool before(std::uint32_t a, std::uint32_t b) const {
    const Loop& x = loops_[a];
    const Loop& y = loops_[b];
    return x.arrival < y.arrival || (x.arrival == y.arrival && a < b);
  }
  // The subtree's lowest index from the node's and its children's.
  void pull(std::uint32_t node) {
    Loop& n = loops_[node];
    std::uint32_t lowest = node;
    if (n.left != nil) lowest = std::min(lowest, loops_[n.left].lowest);
    if (n.right != nil) lowest = std::min(lowest, loops_[n.right].lowest);
    n.lowest = lowest;
  }
  // Nodes of the tree at `node` keyed before `key` go to `left_out`, the others to `right_out`.
  void split(std::uint32_t node, std::uint32_t key, std::uint32_t& left_out,
             std::uint32_t& right_out);
  std::uint32_t merge(std::uint32_t left, std::uint32_t right);
  void insert(std::uint32_t index, std::uint32_t group);
  void erase(std::uint32_t index);
  // The lowest index in the group's tree among the loops that arrived at or before `arrival`.
  std::uint32_t lowest_arrived_by(const Group& group, TimeNs arrival) const;
  std::uint32_t group_of(std::size_t table, DurationNs period, double log_r);
  // log f(Δ) of table t, growing it to hold Δ; false beyond the tables' limit.
  bool grow_to(Table& table, Step age);

  RankingPolicy ranking_;
  std::vector<Loop> loops_;            // index loop − 1
  std::vector<std::size_t> table_of_;  // per loop
  std::vector<DurationNs> period_of_;  // per loop
  std::vector<Table> tables_;
  std::vector<Group> groups_;
  std::unordered_map<GroupKey, std::uint32_t, GroupKeyHash> group_index_;
  std::vector<std::uint32_t> active_;  // the non-empty groups
  // (reliability_until, index) of loops whose log r goes stale then; an entry whose time is
  // no longer its loop's reliability_until is left over and skipped.
  std::priority_queue<std::pair<TimeNs, std::uint32_t>,
                      std::vector<std::pair<TimeNs, std::uint32_t>>, std::greater<>>
      expiries_;
  std::vector<std::uint32_t> path_;              // insert's and erase's path, reused
  std::vector<std::pair<double, Step>> scores_;  // best's per active group: score, age
};

}  // namespace ncsmac::mac
