#include "ncsmac/mac/polling_gateway.hpp"

#include "ncsmac/core/cpu_features.hpp"

#ifdef NCSMAC_AVX2_PATHS
#include <immintrin.h>
#endif

#include <algorithm>
#include <bit>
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
  timed_out_.assign(loop_count_, 0);
  if (!config_.policy->reads_views()) {
    for (std::size_t i = 1; i <= loop_count_; ++i) {
      loop_ids_.push_back(LoopView{static_cast<LoopId>(i)});
    }
  }
  if (!ranking_) return;  // select_next asks the policy: no cached scores
  // Padded to a multiple of 4: the padding never ticks (its age_until is the end of time) or
  // goes stale, and its log r of −infinity makes its score −infinity or NaN.
  const std::size_t padded = (loop_count_ + 3) / 4 * 4;
  constexpr TimeNs never = std::numeric_limits<TimeNs>::max();
  ranks_.age_until.assign(padded, never);
  ranks_.reliability_until.assign(padded, never);
  ranks_.age.assign(padded, 1);
  ranks_.period.assign(padded, 1);
  ranks_.log_f_base.assign(padded, 0);
  ranks_.log_f.assign(padded, 0.0);
  ranks_.log_r.assign(padded, -std::numeric_limits<double>::infinity());
  ranks_.window_data.assign(padded, 0);
  ranks_.window_polls.assign(padded, 0);
  off_path_.assign((padded + 63) / 64, OffPath{});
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
    ranks_.period[i] = ages_.sample_period(static_cast<LoopId>(i + 1));
    // Before any update t_i = 0: Δ̃ = 1 until T_i.
    ranks_.age_until[i] = ranks_.period[i];
    ranks_.log_f[i] = log_f(i);
    ranks_.log_r[i] = 0.0;
    if (ranking_->channel_aware) ranks_.reliability_until[i] = stale;
  }
  avx2_ = config_.avx2_scan && cpu_has_avx2();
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
  const Step age = ranks_.age[index];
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
  for (std::size_t i = 0; i < loop_count_; ++i) {
    ranks_.log_f_base[i] = static_cast<std::int64_t>(log_f_table_[i] * entries);
  }
  return log_f_[static_cast<std::size_t>(ranks_.log_f_base[index]) + static_cast<std::size_t>(age)];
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

void PollingGateway::refresh_reliability(std::size_t index, TimeNs now) {
  const ChannelReliability::Window window = reliability_.window(static_cast<LoopId>(index + 1), now);
  ranks_.window_data[index] = window.counts.data;
  ranks_.window_polls[index] = window.counts.polls;
  ranks_.log_r[index] = log_reliability(window.counts.data, window.counts.polls);
  ranks_.reliability_until[index] = window.next_expiry;
}

inline void PollingGateway::update_rank(std::size_t index, TimeNs now) {
  const DurationNs period = ranks_.period[index];
  Step& age = ranks_.age[index];
  TimeNs& age_until = ranks_.age_until[index];
  // Δ̃ ticks T_i after t_i + age · T_i (GatewayAgeTracker::estimated_age).
  const TimeNs overdue = now - age_until;
  if (overdue >= period) [[unlikely]] {
    // Two ticks or more since the last poll: estimated_age's division; now > t_i.
    const TimeNs arrival = age_until - age * period;  // t_i
    age = 1 + (now - arrival) / period;
    age_until = arrival + age * period;
    ranks_.log_f[index] = log_f(index);
  } else {
    // 0 or 1, as arithmetic (as a bool the compiler branches on it again).
    const Step ticks = static_cast<Step>(static_cast<std::uint64_t>(~overdue) >> 63);
    age += ticks;
    age_until += period & -ticks;
    const auto table_age = static_cast<std::size_t>(age);
    if (table_age < log_f_entries_) {
      ranks_.log_f[index] = log_f_[static_cast<std::size_t>(ranks_.log_f_base[index]) + table_age];
    } else if (ticks != 0) {
      ranks_.log_f[index] = log_f_slow(index);
    }
  }
  if (now >= ranks_.reliability_until[index]) refresh_reliability(index, now);
}

LoopId PollingGateway::select_cached(TimeNs now) {
  // The first loop of largest score: a later loop must score strictly more, and one at
  // −infinity never replaces loop 1, as in select(). About half the loops tick between two
  // polls, at random, so the tick and the comparison are selects, not branches (a branch
  // here mispredicted 11 times per poll).
  std::size_t best = 0;
  double best_score = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < loop_count_; ++i) {
    update_rank(i, now);
    // RankingPolicy::log_score: eq. polmef / eq. wifresh as log r + log f(Δ̃), eq. mef as
    // 0 + log f; never NaN (log_f_slow).
    const double score = ranks_.log_r[i] + ranks_.log_f[i];
    const bool better = score > best_score;
    best = better ? i : best;
    best_score = better ? score : best_score;
  }
  return static_cast<LoopId>(best + 1);
}

#ifdef NCSMAC_AVX2_PATHS
namespace {

// The lanes of a mask of four 64-bit lanes, as four bits.
[[gnu::target("avx2")]] inline std::uint64_t lanes_of(__m256i mask) {
  return static_cast<std::uint64_t>(_mm256_movemask_pd(_mm256_castsi256_pd(mask)));
}

// Each lane keeps the better of its (score, loop) and the other's: the higher score, of equal
// scores the lower loop index.
[[gnu::target("avx2")]] inline void keep_better(__m256d& score, __m256i& loop, __m256d other_score,
                                                __m256i other_loop) {
  const __m256d higher = _mm256_cmp_pd(other_score, score, _CMP_GT_OQ);
  const __m256d equal = _mm256_cmp_pd(other_score, score, _CMP_EQ_OQ);
  const __m256d lower_index = _mm256_castsi256_pd(_mm256_cmpgt_epi64(loop, other_loop));
  const __m256d better = _mm256_or_pd(higher, _mm256_and_pd(equal, lower_index));
  score = _mm256_blendv_pd(score, other_score, better);
  loop = _mm256_castpd_si256(
      _mm256_blendv_pd(_mm256_castsi256_pd(loop), _mm256_castsi256_pd(other_loop), better));
}

}  // namespace

// select_cached four loops at a time, in two passes. First each lane does update_rank's common
// path (at most one tick, its log f from the table) and marks a loop off that path (two ticks
// or more, a tick past the table, a stale log r), which it leaves as it was but for its tick;
// each lane keeps the first largest score of its loops on the path (i ≡ lane mod 4), and the
// four give the best of them: the highest score, of equal scores the lowest index. Then the
// scalar code finishes the marked loops, one bit of a word each (a loop over the set bits: no
// branch per block, whose outcome would be a coin toss), and a marked loop replaces the choice
// when it comes first in that order. That is select_cached's choice: its first largest score.
[[gnu::target("avx2")]] LoopId PollingGateway::select_cached_avx2(TimeNs now) {
  const __m256i now4 = _mm256_set1_epi64x(now);
  const __m256i zero = _mm256_setzero_si256();
  const __m256i entries = _mm256_set1_epi64x(static_cast<std::int64_t>(log_f_entries_));
  const __m256d minus_infinity = _mm256_set1_pd(-std::numeric_limits<double>::infinity());
  const double* const table = log_f_.data();
  // The arrays' addresses in locals: a store through __m256i* may alias anything, the
  // vectors' own pointers included, which the loop would then load again after every store.
  const auto words = [](auto& v) { return reinterpret_cast<__m256i*>(v.data()); };
  __m256i* const periods = words(ranks_.period);
  __m256i* const ages_until = words(ranks_.age_until);
  __m256i* const ages = words(ranks_.age);
  __m256i* const bases = words(ranks_.log_f_base);
  __m256i* const reliable_until = words(ranks_.reliability_until);
  double* const log_fs = ranks_.log_f.data();
  const double* const log_rs = ranks_.log_r.data();
  const std::size_t blocks = ranks_.age.size() / 4;
  OffPath* const marked = off_path_.data();
  OffPath marks;  // of the word of 16 blocks in hand, in registers
  __m256d best_score = minus_infinity;
  __m256i best = zero;
  __m256i index = _mm256_setr_epi64x(0, 1, 2, 3);
  const __m256i four = _mm256_set1_epi64x(4);
  for (std::size_t b = 0; b < blocks; ++b) {
    const std::size_t i = 4 * b;
    const unsigned shift = 4 * (b % 16);
    const __m256i period = _mm256_loadu_si256(periods + b);
    __m256i age_until = _mm256_loadu_si256(ages_until + b);
    __m256i age = _mm256_loadu_si256(ages + b);
    const __m256i overdue = _mm256_sub_epi64(now4, age_until);
    const __m256i at_most_one = _mm256_cmpgt_epi64(period, overdue);  // overdue < T_i
    const __m256i ticks = _mm256_andnot_si256(_mm256_cmpgt_epi64(zero, overdue), at_most_one);
    age = _mm256_sub_epi64(age, ticks);  // a tick is −1 in a mask
    age_until = _mm256_add_epi64(age_until, _mm256_and_si256(period, ticks));
    _mm256_storeu_si256(ages + b, age);
    _mm256_storeu_si256(ages_until + b, age_until);
    const __m256i in_table = _mm256_cmpgt_epi64(entries, age);
    const __m256i looked_up = _mm256_and_si256(in_table, at_most_one);
    const __m256i slot = _mm256_add_epi64(_mm256_loadu_si256(bases + b), age);
    const __m256d log_f = _mm256_mask_i64gather_pd(_mm256_loadu_pd(log_fs + i), table, slot,
                                                   _mm256_castsi256_pd(looked_up), 8);
    _mm256_storeu_pd(log_fs + i, log_f);
    const __m256i fresh = _mm256_cmpgt_epi64(_mm256_loadu_si256(reliable_until + b), now4);
    // A tick past the table, whose log f update_rank would not take (it sees the tick done).
    const __m256i past_table = _mm256_andnot_si256(in_table, ticks);
    const __m256i on_path = _mm256_andnot_si256(past_table, _mm256_and_si256(at_most_one, fresh));
    marks.several_ticks |= (lanes_of(at_most_one) ^ 0xFU) << shift;
    marks.past_table |= lanes_of(past_table) << shift;
    marks.any |= (lanes_of(on_path) ^ 0xFU) << shift;
    if (shift == 60 || b + 1 == blocks) {
      marked[b / 16] = marks;
      marks = OffPath{};
    }
    // RankingPolicy::log_score, as select_cached adds it; −infinity off the path, for now.
    const __m256d score = _mm256_blendv_pd(minus_infinity, _mm256_add_pd(_mm256_loadu_pd(log_rs + i), log_f),
                                           _mm256_castsi256_pd(on_path));
    const __m256d better = _mm256_cmp_pd(score, best_score, _CMP_GT_OQ);
    best_score = _mm256_blendv_pd(best_score, score, better);
    best = _mm256_castpd_si256(
        _mm256_blendv_pd(_mm256_castsi256_pd(best), _mm256_castsi256_pd(index), better));
    index = _mm256_add_epi64(index, four);
  }
  // The four lanes' best in two rounds of pairs and without a branch: which lane wins is a
  // coin toss at every poll, which a branch mispredicted.
  keep_better(best_score, best, _mm256_permute2f128_pd(best_score, best_score, 1),
              _mm256_permute2x128_si256(best, best, 1));
  keep_better(best_score, best, _mm256_permute_pd(best_score, 0b0101),
              _mm256_castpd_si256(_mm256_permute_pd(_mm256_castsi256_pd(best), 0b0101)));
  auto chosen = static_cast<std::size_t>(_mm256_extract_epi64(best, 0));
  double chosen_score = _mm256_cvtsd_f64(best_score);
  for (std::size_t w = 0; w < off_path_.size(); ++w) {
    const OffPath word = off_path_[w];
    for (std::uint64_t bits = word.any; bits != 0; bits &= bits - 1) {
      const auto bit = static_cast<unsigned>(std::countr_zero(bits));
      const std::size_t loop = 64 * w + bit;
      if ((word.several_ticks >> bit) & 1U) {
        update_rank(loop, now);  // untouched by the lanes
      } else {
        if ((word.past_table >> bit) & 1U) ranks_.log_f[loop] = log_f_slow(loop);
        if (now >= ranks_.reliability_until[loop]) refresh_reliability(loop, now);
      }
      const double score = ranks_.log_r[loop] + ranks_.log_f[loop];
      if (score > chosen_score || (score == chosen_score && loop < chosen)) {
        chosen = loop;
        chosen_score = score;
      }
    }
  }
  return static_cast<LoopId>(chosen + 1);
}
#else
// Without the AVX2 paths avx2_ is always false (cpu_has_avx2): never called.
LoopId PollingGateway::select_cached_avx2(TimeNs now) { return select_cached(now); }
#endif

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
  return avx2_ ? select_cached_avx2(now) : select_cached(now);
}

void PollingGateway::poll_next(TimeNs now, MacActions& out) {
  const LoopId loop = select_next(now);
  polled_loop_ = loop;
  poll_time_ = now;
  reliability_.on_poll_sent(now, loop);
  reliability_changed(loop, now, true);  // TX^P + 1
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
    const std::size_t index = loop - 1U;
    ranks_.age[index] = 1;
    ranks_.age_until[index] = now + ranks_.period[index];
    ranks_.log_f[index] = log_f(index);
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
  reliability_changed(loop, now, false);  // RX^D + 1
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
