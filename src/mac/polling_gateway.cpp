#include "ncsmac/mac/polling_gateway.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>

#include "ncsmac/mac/gateway_loop_views.hpp"

namespace ncsmac::mac {

namespace {

void check(bool ok, const std::string& problem) {
  if (!ok) throw std::invalid_argument("PollingGateway: " + problem);
}

// Tables stop growing here; larger arguments are computed on each use (the same values).
constexpr std::size_t max_log_f_entries = std::size_t{1} << 16;  // per table
constexpr std::size_t max_log_f_total = std::size_t{1} << 22;    // all tables: 32 MiB
constexpr std::size_t max_log_r_dim = 256;

}  // namespace

PollingGateway::PollingGateway(PollingGatewayConfig config, std::size_t loop_count,
                               DurationNs sample_period,
                               std::vector<const ErrorModel*> error_models)
    : config_(config),
      loop_count_(loop_count),
      error_models_(std::move(error_models)),
      ages_(config.loop_sample_periods.empty() ? GatewayAgeTracker(loop_count, sample_period)
                                               : GatewayAgeTracker(config.loop_sample_periods)),
      reliability_(loop_count, config.reliability_window) {
  check(config_.policy != nullptr, "a scheduling policy is required");
  check(ages_.loop_count() == loop_count,
        "give one sampling period per loop in loop_sample_periods, or none");
  ranking_ = config_.policy->ranking();
  check(loop_count >= 1 && loop_count <= max_loop_id,
        "loop_count must be in 1..max_loop_id, got " + std::to_string(loop_count));
  check(config_.poll_timeout > 0, "poll_timeout must be > 0 ns");
  check(error_models_.empty() || error_models_.size() == loop_count,
        "give one error model per loop or none");
  if (config_.policy->needs_error_models()) {
    check_error_models(error_models_, loop_count, ranking_, "PollingGateway");
  }
  static_assert(sizeof(LoopRank) == 56);
  timed_out_.assign(loop_count_, 0);
  if (!config_.policy->reads_views()) {
    for (std::size_t i = 1; i <= loop_count_; ++i) {
      loop_ids_.push_back(LoopView{static_cast<LoopId>(i)});
    }
  }
  if (!ranking_) return;  // select_next asks the policy: no cached scores
  ranks_.assign(loop_count_, LoopRank{});
  log_f_table_.assign(loop_count_, 0);
  if (ranking_->metric == RankingMetric::age) {
    log_f_models_.push_back(nullptr);
  } else {
    std::unordered_map<const ErrorModel*, std::size_t> table_of;
    for (std::size_t i = 0; i < loop_count_; ++i) {
      const auto [it, added] = table_of.try_emplace(error_models_[i], log_f_models_.size());
      if (added) log_f_models_.push_back(error_models_[i]);
      log_f_table_[i] = it->second;
    }
  }
  for (std::size_t i = 0; i < loop_count_; ++i) {
    LoopRank& rank = ranks_[i];
    rank.period = ages_.sample_period(static_cast<LoopId>(i + 1));
    // Before any update t_i = 0: Δ̃ = 1 until T_i.
    rank.age_until = rank.period;
    rank.log_f = log_f(rank, i);
    if (!ranking_->channel_aware) {
      rank.reliability_until = std::numeric_limits<TimeNs>::max();
    }
  }
  if (loop_count_ >= grouped_min_loops)
    index_ = std::make_unique<GroupedRankingIndex>(*ranking_, ages_, error_models_);
}

std::vector<LoopView> PollingGateway::loop_views(TimeNs now) const {
  return gateway_loop_views(now, ages_, reliability_, error_models_);
}

double PollingGateway::log_f_slow(std::size_t index) {
  // As RankingPolicy::log_score computes f's logarithm. A NaN is kept as −infinity: log r is
  // finite (r = (d + 1)/(p + 1)), so log r + log f is NaN exactly when log f is, and a NaN
  // score ranks as −infinity.
  const auto value_at = [&](std::size_t table, Step a) {
    const ErrorModel* model = log_f_models_[table];
    double value = 0.0;
    if (model == nullptr) {
      value = a > 0 ? std::log(static_cast<double>(a)) : -std::numeric_limits<double>::infinity();
    } else {
      value = log_error_metric(ranking_->metric, *model, a);
    }
    return std::isnan(value) ? -std::numeric_limits<double>::infinity() : value;
  };
  const Step age = ranks_[index].age;
  const auto needed = static_cast<std::size_t>(age) + 1;
  const std::size_t tables = log_f_models_.size();
  const std::size_t limit =
      std::max(std::size_t{64}, std::min(max_log_f_entries, max_log_f_total / tables));
  if (age < 0 || needed > limit) return value_at(log_f_table_[index], age);  // (throws for Δ < 0)
  const std::size_t entries =
      std::min(limit, std::max({needed, 2 * log_f_entries_, std::size_t{64}}));
  std::vector<double> grown(tables * entries);
  for (std::size_t t = 0; t < tables; ++t) {
    for (std::size_t a = 0; a < entries; ++a) {
      grown[t * entries + a] =
          a < log_f_entries_ ? log_f_[t * log_f_entries_ + a] : value_at(t, static_cast<Step>(a));
    }
  }
  log_f_ = std::move(grown);
  log_f_entries_ = entries;
  for (std::size_t i = 0; i < loop_count_; ++i) ranks_[i].log_f_base = log_f_table_[i] * entries;
  return log_f_[ranks_[index].log_f_base + static_cast<std::size_t>(age)];
}

double PollingGateway::log_reliability_slow(std::size_t data, std::size_t polls) {
  // As ChannelReliability::reliability and RankingPolicy::log_score compute it.
  const double value = std::log(static_cast<double>(data + 1) / static_cast<double>(polls + 1));
  const std::size_t needed = std::max(data, polls) + 1;
  if (needed > max_log_r_dim) return value;
  if (needed > log_r_dim_) {
    std::size_t shift = std::max<std::size_t>(log_r_shift_, 4);
    while ((std::size_t{1} << shift) < needed) ++shift;
    std::vector<double> grown(std::size_t{1} << (2 * shift),
                              std::numeric_limits<double>::quiet_NaN());
    for (std::size_t p = 0; p < log_r_dim_; ++p) {
      for (std::size_t d = 0; d < log_r_dim_; ++d) {
        grown[(p << shift) | d] = log_r_[(p << log_r_shift_) | d];
      }
    }
    log_r_ = std::move(grown);
    log_r_shift_ = shift;
    log_r_dim_ = std::size_t{1} << shift;
  }
  log_r_[(polls << log_r_shift_) | data] = value;
  return value;
}

inline void PollingGateway::refresh_reliability(LoopRank& rank, LoopId loop, TimeNs now) {
  const ChannelReliability::Window window = reliability_.window(loop, now);
  rank.log_r = log_reliability(window.counts.data, window.counts.polls);
  rank.reliability_until = window.next_expiry;
}

template <bool channel_aware>
LoopId PollingGateway::select_cached(TimeNs now) {
  // The first loop of largest score: a later loop must score strictly more, and one at
  // −infinity never replaces loop 1, as in select(). About half the loops tick between two
  // polls, at random, so the tick and the comparison are selects, not branches (a branch
  // here mispredicted 11 times per poll).
  std::size_t best = 0;
  double best_score = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < loop_count_; ++i) {
    LoopRank& rank = ranks_[i];
    const DurationNs period = rank.period;
    // Δ̃ ticks T_i after t_i + age · T_i (GatewayAgeTracker::estimated_age).
    const TimeNs overdue = now - rank.age_until;
    if (overdue >= period) [[unlikely]] {
      // Two ticks or more since the last poll: estimated_age's division; now > t_i.
      const TimeNs arrival = rank.age_until - rank.age * period;  // t_i
      rank.age = 1 + (now - arrival) / period;
      rank.age_until = arrival + rank.age * period;
      rank.log_f = log_f(rank, i);
    } else {
      // 0 or 1, as arithmetic (as a bool the compiler branches on it again).
      const Step ticks = static_cast<Step>(static_cast<std::uint64_t>(~overdue) >> 63);
      rank.age += ticks;
      rank.age_until += period & -ticks;
      const auto age = static_cast<std::size_t>(rank.age);
      if (age < log_f_entries_) {
        rank.log_f = log_f_[rank.log_f_base + age];
      } else if (ticks != 0) {
        rank.log_f = log_f_slow(i);
      }
    }
    double score = rank.log_f;  // eq. mef
    if constexpr (channel_aware) {
      if (now >= rank.reliability_until) {
        refresh_reliability(rank, static_cast<LoopId>(i + 1), now);
      }
      // RankingPolicy::log_score: eq. polmef / eq. wifresh as log r + log f(Δ̃); never NaN
      // (log_f_slow).
      score = rank.log_r + rank.log_f;
    }
    const bool better = score > best_score;
    best = better ? i : best;
    best_score = better ? score : best_score;
  }
  return static_cast<LoopId>(best + 1);
}

LoopId PollingGateway::select_next(TimeNs now) {
  if (!ranking_ || now < last_select_) {
    // Another policy, or time went back (the trackers report it as the views would). A policy
    // that reads only the ids gets the ids, without building N views per poll.
    if (!loop_ids_.empty()) return config_.policy->select(now, stats_.polls_sent, loop_ids_);
    return config_.policy->select(now, stats_.polls_sent, loop_views(now));
  }
  last_select_ = now;
  if (index_) {
    index_->refresh_reliability(now, reliability_);
    if (index_->beats_scan()) {
      const LoopId loop = index_->best(now);
      if (loop != no_loop) {
        ++grouped_selections_;
        return loop;
      }
    }
  }
  return ranking_->channel_aware ? select_cached<true>(now) : select_cached<false>(now);
}

void PollingGateway::poll_next(TimeNs now, MacActions& out) {
  const LoopId loop = select_next(now);
  polled_loop_ = loop;
  poll_time_ = now;
  reliability_.on_poll_sent(now, loop);
  reliability_changed(loop);  // TX^P + 1
  out.transmit.emplace_back(MacHeader{next_sequence_++, gateway_address, node_address(loop)},
                            Poll{loop});
  ++stats_.polls_sent;
  timed_out_[loop - 1U] = 0;  // its next answer is this poll's
  if (!ranking_) config_.policy->on_poll_sent(now, loop);
}

void PollingGateway::start(TimeNs now, MacActions& out) {
  time_.enter(now, "PollingGateway", 0, "start");
  started_ = true;
  poll_next(now, out);
}

void PollingGateway::handle_frame(TimeNs now, const Frame& frame, MacActions& out) {
  time_.enter(now, "PollingGateway", 0, "handle_frame");
  ++stats_.frames_received;
  const auto* data = std::get_if<Data>(&frame.payload);
  if (data == nullptr || frame.header.destination != gateway_address) {
    ++stats_.frames_ignored;
    return;
  }
  const LoopId loop = data->loop_id;
  if (!is_from_a_node_of(frame, *data, loop_count_)) {
    ++stats_.frames_rejected;  // an unknown source
    return;
  }
  out.deliver.push_back(*data);
  if (ages_.on_data(now, loop, data->generation_step) && ranking_) {
    // A fresher update: t_i = now, Δ̃ = 1 until now + T_i (an older or repeated one changes
    // nothing).
    LoopRank& rank = ranks_[loop - 1U];
    rank.age = 1;
    rank.age_until = now + rank.period;
    rank.log_f = log_f(rank, loop - 1U);
    if (index_) index_->set_arrival(loop, now);
  }
  if (!ranking_) config_.policy->on_update_delivered(now, loop);
  if (!started_) return;
  if (loop != polled_loop_) {
    stats_.late_poll_answers += timed_out_[loop - 1U];
    timed_out_[loop - 1U] = 0;
    return;
  }
  const DurationNs round_trip = now - poll_time_;
  ++stats_.poll_round_trips;
  stats_.poll_round_trip_total_ns += round_trip;
  stats_.poll_round_trip_max_ns = std::max(stats_.poll_round_trip_max_ns, round_trip);
  reliability_.on_data_received(now, loop);
  reliability_changed(loop);  // RX^D + 1
  if (!ranking_) config_.policy->on_poll_answered(now, loop);
  poll_next(now, out);
}

void PollingGateway::handle_timer(TimeNs now, MacActions& out) {
  time_.enter(now, "PollingGateway", 0, "handle_timer");
  if (!started_ || now < poll_time_ + config_.poll_timeout) return;
  ++stats_.poll_timeouts;
  timed_out_[polled_loop_ - 1U] = 1;
  if (!ranking_) config_.policy->on_poll_timed_out(now, polled_loop_);
  poll_next(now, out);
}

std::optional<TimeNs> PollingGateway::next_wakeup() const {
  if (!started_) return std::nullopt;
  return poll_time_ + config_.poll_timeout;
}

}  // namespace ncsmac::mac
