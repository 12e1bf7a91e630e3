#include "ncsmac/mac/grouped_ranking_index.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

namespace ncsmac::mac {

namespace {

// Tables stop growing here (as the polling gateway's); a head older than that is scanned.
constexpr std::size_t max_entries = std::size_t{1} << 16;  // per table
constexpr std::size_t max_total = std::size_t{1} << 22;    // all tables: 32 MiB

// A treap priority from the loop's index (murmur3's finaliser): deterministic, and as good
// as random for the tree's expected depth O(log N) whatever the keys' order.
std::uint32_t mix(std::uint32_t x) {
  x += 0x9E3779B9U;
  x ^= x >> 16;
  x *= 0x85EBCA6BU;
  x ^= x >> 13;
  x *= 0xC2B2AE35U;
  x ^= x >> 16;
  return x;
}

}  // namespace

std::size_t GroupedRankingIndex::GroupKeyHash::operator()(const GroupKey& key) const {
  std::uint64_t h = key.log_r_bits * 0x9E3779B97F4A7C15ULL;
  h ^= static_cast<std::uint64_t>(key.period) + 0x632BE59BD9B4E019ULL + (h << 6) + (h >> 2);
  h ^= static_cast<std::uint64_t>(key.table) + 0x9E3779B97F4A7C15ULL + (h << 6) + (h >> 2);
  return static_cast<std::size_t>(h);
}

GroupedRankingIndex::GroupedRankingIndex(RankingPolicy ranking, const GatewayAgeTracker& ages,
                                         const std::vector<const ErrorModel*>& error_models)
    : ranking_(ranking),
      loops_(ages.loop_count()),
      table_of_(ages.loop_count(), 0),
      period_of_(ages.loop_count()) {
  if (ranking_.metric == RankingMetric::age) {
    tables_.push_back(Table{});
  } else {
    std::unordered_map<const ErrorModel*, std::size_t> table_of;
    for (std::size_t i = 0; i < loops_.size(); ++i) {
      const auto [it, added] = table_of.try_emplace(error_models[i], tables_.size());
      if (added) {
        tables_.emplace_back();
        tables_.back().model = error_models[i];
      }
      table_of_[i] = it->second;
    }
  }
  for (Table& table : tables_) grow_to(table, 1);
  for (std::size_t i = 0; i < loops_.size(); ++i) {
    const auto loop = static_cast<LoopId>(i + 1);
    Loop& entry = loops_[i];
    entry.arrival = ages.freshest_arrival(loop);
    // An empty window: r = 1, log r = 0, until an event is counted.
    entry.reliability_until = std::numeric_limits<TimeNs>::max();
    entry.priority = mix(static_cast<std::uint32_t>(i));
    period_of_[i] = ages.sample_period(loop);
    insert(static_cast<std::uint32_t>(i), group_of(table_of_[i], period_of_[i], 0.0));
  }
}

bool GroupedRankingIndex::grow_to(Table& table, Step age) {
  const auto size = table.log_f.size();
  if (age >= 0 && static_cast<std::size_t>(age) < size) return true;
  const std::size_t limit =
      std::max(std::size_t{64}, std::min(max_entries, max_total / tables_.size()));
  const auto needed = static_cast<std::size_t>(age) + 1;
  if (age < 0 || needed > limit) return false;
  const std::size_t entries = std::min(limit, std::max({needed, 2 * size, std::size_t{64}}));
  table.log_f.resize(entries);
  for (std::size_t a = size; a < entries; ++a) {
    const auto delta = static_cast<Step>(a);
    // As the polling gateway's scan and RankingPolicy::log_metric compute it; NaN ranks as
    // −infinity.
    double value = 0.0;
    if (table.model == nullptr) {
      value = delta > 0 ? std::log(static_cast<double>(delta))
                        : -std::numeric_limits<double>::infinity();
    } else {
      value = log_error_metric(ranking_.metric, *table.model, delta);
    }
    if (std::isnan(value)) value = -std::numeric_limits<double>::infinity();
    table.log_f[a] = value;
    if (a == 1) table.monotone_below = 2;
    if (a >= 2 && table.monotone_below == delta && value >= table.log_f[a - 1]) {
      table.monotone_below = delta + 1;
    }
  }
  return true;
}

std::uint32_t GroupedRankingIndex::group_of(std::size_t table, DurationNs period, double log_r) {
  const GroupKey key{table, period, std::bit_cast<std::uint64_t>(log_r)};
  const auto [it, added] =
      group_index_.try_emplace(key, static_cast<std::uint32_t>(groups_.size()));
  if (added) {
    Group& group = groups_.emplace_back();
    group.table = table;
    group.period = period;
    group.log_r = log_r;
  }
  return it->second;
}

void GroupedRankingIndex::split(std::uint32_t node, std::uint32_t key, std::uint32_t& left_out,
                                std::uint32_t& right_out) {
  if (node == nil) {
    left_out = right_out = nil;
    return;
  }
  if (before(node, key)) {
    split(loops_[node].right, key, loops_[node].right, right_out);
    left_out = node;
  } else {
    split(loops_[node].left, key, left_out, loops_[node].left);
    right_out = node;
  }
  pull(node);
}

std::uint32_t GroupedRankingIndex::merge(std::uint32_t left, std::uint32_t right) {
  if (left == nil) return right;
  if (right == nil) return left;
  if (loops_[left].priority > loops_[right].priority) {
    loops_[left].right = merge(loops_[left].right, right);
    pull(left);
    return left;
  }
  loops_[right].left = merge(left, loops_[right].left);
  pull(right);
  return right;
}

void GroupedRankingIndex::insert(std::uint32_t index, std::uint32_t group_index) {
  Group& group = groups_[group_index];
  Loop& entry = loops_[index];
  entry.group = group_index;
  if (group.root == nil) {
    group.active_at = active_.size();
    active_.push_back(group_index);
  }
  // Down to the first node of lower priority, then split there: expected O(log N).
  std::uint32_t* link = &group.root;
  std::vector<std::uint32_t>& path = path_;
  path.clear();
  while (*link != nil && loops_[*link].priority > entry.priority) {
    path.push_back(*link);
    link = before(index, *link) ? &loops_[*link].left : &loops_[*link].right;
  }
  split(*link, index, entry.left, entry.right);
  *link = index;
  pull(index);
  for (auto k = path.size(); k-- > 0;) pull(path[k]);
  if (group.head == nil || before(index, group.head)) group.head = index;
}

void GroupedRankingIndex::erase(std::uint32_t index) {
  Group& group = groups_[loops_[index].group];
  std::uint32_t* link = &group.root;
  std::vector<std::uint32_t>& path = path_;
  path.clear();
  while (*link != index) {
    path.push_back(*link);
    link = before(index, *link) ? &loops_[*link].left : &loops_[*link].right;
  }
  *link = merge(loops_[index].left, loops_[index].right);
  for (auto k = path.size(); k-- > 0;) pull(path[k]);
  loops_[index].left = loops_[index].right = nil;
  loops_[index].group = nil;
  if (group.root == nil) {
    group.head = nil;
    const std::uint32_t moved = active_.back();
    active_[group.active_at] = moved;
    groups_[moved].active_at = group.active_at;
    active_.pop_back();
    return;
  }
  if (group.head == index) {
    std::uint32_t node = group.root;
    while (loops_[node].left != nil) node = loops_[node].left;
    group.head = node;
  }
}

void GroupedRankingIndex::set_arrival(LoopId loop, TimeNs arrival) {
  const auto index = static_cast<std::uint32_t>(loop - 1U);
  const std::uint32_t group = loops_[index].group;
  erase(index);
  loops_[index].arrival = arrival;
  insert(index, group);
}

void GroupedRankingIndex::reliability_changed(LoopId loop) {
  if (!ranking_.channel_aware) return;
  const auto index = static_cast<std::uint32_t>(loop - 1U);
  Loop& entry = loops_[index];
  if (entry.reliability_until == stale) return;  // already due
  entry.reliability_until = stale;
  expiries_.emplace(stale, index);
}

void GroupedRankingIndex::refresh_reliability(TimeNs now, const ChannelReliability& reliability) {
  if (!ranking_.channel_aware) return;
  while (!expiries_.empty() && expiries_.top().first <= now) {
    const auto [until, index] = expiries_.top();
    expiries_.pop();
    Loop& entry = loops_[index];
    if (entry.reliability_until != until) continue;  // left over
    const ChannelReliability::Window window =
        reliability.window(static_cast<LoopId>(index + 1), now);
    // As ChannelReliability::reliability and RankingPolicy::log_score compute it.
    const double log_r = std::log(static_cast<double>(window.counts.data + 1) /
                                  static_cast<double>(window.counts.polls + 1));
    entry.reliability_until = window.next_expiry;
    if (window.next_expiry != std::numeric_limits<TimeNs>::max()) {
      expiries_.emplace(window.next_expiry, index);
    }
    if (std::bit_cast<std::uint64_t>(log_r) == std::bit_cast<std::uint64_t>(entry.log_r)) {
      continue;
    }
    erase(index);
    entry.log_r = log_r;
    insert(index, group_of(table_of_[index], period_of_[index], log_r));
  }
}

std::uint32_t GroupedRankingIndex::lowest_arrived_by(const Group& group, TimeNs arrival) const {
  std::uint32_t lowest = nil;
  std::uint32_t node = group.root;
  while (node != nil) {
    const Loop& n = loops_[node];
    if (n.arrival <= arrival) {
      // It and its left subtree (keyed before it) arrived by then.
      lowest = std::min(lowest, node);
      if (n.left != nil) lowest = std::min(lowest, loops_[n.left].lowest);
      node = n.right;
    } else {
      node = n.left;
    }
  }
  return lowest;
}

LoopId GroupedRankingIndex::best(TimeNs at) {
  // Each group's largest score, its head's, and the head's age.
  double best_score = -std::numeric_limits<double>::infinity();
  scores_.resize(active_.size());
  for (std::size_t k = 0; k < active_.size(); ++k) {
    const Group& group = groups_[active_[k]];
    const TimeNs arrival = loops_[group.head].arrival;
    // GatewayAgeTracker::estimated_age.
    const Step age = at < arrival ? 1 : 1 + (at - arrival) / group.period;
    Table& table = tables_[group.table];
    if (age >= table.monotone_below) {
      if (!grow_to(table, age) || age >= table.monotone_below) return no_loop;
    }
    const double log_f = table.log_f[static_cast<std::size_t>(age)];
    // RankingPolicy::log_score: eq. polmef / eq. wifresh as log r + log f(Δ̃), eq. mef as log f.
    const double score = ranking_.channel_aware ? group.log_r + log_f : log_f;
    scores_[k] = {score, age};
    best_score = std::max(best_score, score);
  }
  // Of the groups at the largest score, the lowest loop on its plateau.
  std::uint32_t lowest = nil;
  for (std::size_t k = 0; k < active_.size(); ++k) {
    if (scores_[k].first != best_score) continue;
    const Group& group = groups_[active_[k]];
    // The plateau: the smallest age whose score is the head's. Scores, log r + log f(Δ) as
    // rounded, do not decrease with Δ (log f does not, and rounding keeps the order), so a
    // binary search over 1..head's age finds it; equal sums of unequal log f count as ties,
    // as in the scan.
    const std::vector<double>& log_f = tables_[group.table].log_f;
    const bool add_log_r = ranking_.channel_aware;
    Step low = 1;
    Step high = scores_[k].second;
    while (low < high) {
      const Step middle = low + (high - low) / 2;
      const double log_f_middle = log_f[static_cast<std::size_t>(middle)];
      const double score = add_log_r ? group.log_r + log_f_middle : log_f_middle;
      if (score < best_score) {
        low = middle + 1;
      } else {
        high = middle;
      }
    }
    const Step plateau = low;
    // Δ̃ ≥ plateau exactly for t_i ≤ at − (plateau − 1) · T_i; every loop when plateau ≤ 1.
    const TimeNs by =
        plateau <= 1 ? std::numeric_limits<TimeNs>::max() : at - (plateau - 1) * group.period;
    lowest = std::min(lowest, lowest_arrived_by(group, by));
  }
  return static_cast<LoopId>(lowest + 1);
}

}  // namespace ncsmac::mac
