// The GW of the polling protocols, WiFresh and polling MEF (pMEF) (paper, "WiFresh" and
// "Our Proposed Polling-based MEF Scheduler"). Asynchronous, without slots: the GW polls one
// loop at a time, the one its SchedulingPolicy selects (WiFresh: eq. wifresh, pMEF: eq. polmef;
// any registered policy works), and "immediately begins with the next polling procedure once the
// outstanding poll packet has been responded to by a data packet". A poll that is not answered
// within poll_timeout is given up and the next best loop is polled; it stays counted as a poll
// without data in ChannelReliability (eq. channelrel).
//
// Every data frame from a node of loops 1..N (is_from_a_node_of, mac/gateway_mac.hpp) is
// delivered and updates Δ̃ (GatewayAgeTracker), also one from a loop that was not polled (e.g. an
// answer after its timeout); only the answer to the outstanding poll counts as RX^D, as a round
// trip in stats(), and triggers the next poll. An answer after its poll's timeout counts as late
// (MacStats::late_poll_answers). Any other data frame is rejected
// (not delivered). The policy hears every poll sent, answered and
// timed out and every delivered update (its feedback hooks), unless it is of the ranking
// family, which ignores them.
//
// A policy of the ranking family (SchedulingPolicy::ranking(), e.g. RankedPolicy) is ranked by
// the gateway's cached scorer, which keeps each loop's log f(Δ̃) and log r between polls and
// makes the same choice as the policy's select() over loop_views(now): a scan of the N loops
// (four at a time on AVX2), or, from grouped_min_loops loops on while the loops fall into few
// groups, a GroupedRankingIndex (O(G + log N) per poll); any other policy is asked
// select(now, stats().polls_sent, loop_views(now)) at each poll.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "ncsmac/control/error_model.hpp"
#include "ncsmac/mac/channel_reliability.hpp"
#include "ncsmac/mac/gateway_age_tracker.hpp"
#include "ncsmac/mac/gateway_mac.hpp"
#include "ncsmac/mac/grouped_ranking_index.hpp"
#include "ncsmac/mac/ranked_policy.hpp"
#include "ncsmac/mac/scheduling_policy.hpp"
#include "ncsmac/mac/time_contract.hpp"

namespace ncsmac::mac {

struct PollingGatewayConfig {
  // Non-null. A policy may keep state: give each gateway its own (policy_registry.hpp).
  std::shared_ptr<SchedulingPolicy> policy = std::make_shared<RankedPolicy>("pmef", pmef());
  DurationNs poll_timeout = 8 * kMillisecond;  // > 0; the paper's poll round trip was < 1 slot
  DurationNs reliability_window = default_reliability_window;  // eq. channelrel: 0.5 s
  // Each loop's own period T_i, the unit of its Δ̃ (index loop − 1); empty: every loop at the
  // constructor's sample_period.
  std::vector<DurationNs> loop_sample_periods{};
  // The cached scorer's scan of the N scores runs on AVX2 where the CPU has it (the same
  // choices as the scalar scan); false keeps it scalar, as on a CPU without AVX2 (its tests).
  bool avx2_scan = true;
};

class PollingGateway final : public GatewayMac {
 public:
  // loop_count 1..max_loop_id; sample_period T_s > 0 for Δ̃ (paper: 10 ms; each loop's own
  // with config.loop_sample_periods); error_models:
  // empty, or one per loop (index loop − 1), each non-null when the policy's metric is mse or
  // nmse. The models must outlive the gateway. std::invalid_argument for a bad config.
  PollingGateway(PollingGatewayConfig config, std::size_t loop_count, DurationNs sample_period,
                 std::vector<const ErrorModel*> error_models = {});

  // Polls the best loop at `now`.
  void start(TimeNs now, MacActions& out) override;
  // Data: delivered; if it answers the outstanding poll, the next poll goes out at once.
  void handle_frame(TimeNs now, const Frame& frame, MacActions& out) override;
  // At or after the outstanding poll's deadline: gives it up and polls the next best loop.
  void handle_timer(TimeNs now, MacActions& out) override;
  // The outstanding poll's deadline (poll time + poll_timeout); nullopt before start().
  std::optional<TimeNs> next_wakeup() const override;

  const PollingGatewayConfig& config() const { return config_; }
  const GatewayAgeTracker& age_tracker() const { return ages_; }
  const ChannelReliability& channel_reliability() const { return reliability_; }
  // The loop of the outstanding poll (no_loop before start()).
  LoopId polled_loop() const { return polled_loop_; }

  // The views the policy selects from at `now` (index loop − 1), for inspection and tests.
  std::vector<LoopView> loop_views(TimeNs now) const;

  // From this many loops on a ranking policy keeps a GroupedRankingIndex, and a poll asks it
  // while it beats the scan (GroupedRankingIndex::beats_scan: few groups). Measured
  // (bench/README.md, issue 17, session of 2026-12-24): pMEF on the lab preset breaks even at
  // 64 loops (its upkeep, a few regroupings per poll, against the scan), and at 15 loops the
  // index would answer 4 of 5,300 polls (G > N/4).
  static constexpr std::size_t grouped_min_loops = 64;
  // Polls the index answered (the others scanned), for tests and benchmarks.
  std::uint64_t grouped_selections() const { return grouped_selections_; }
  // Whether the scan runs on AVX2 (config().avx2_scan and a CPU that has it).
  bool avx2_scan() const { return avx2_; }

 private:
  CallTimeCheck time_;  // now never decreases between calls (mac/time_contract.hpp)
  // The inputs of each loop's score, one array per field (index loop − 1) for the scan, which
  // reads them four loops at a time: Δ̃ (kept as age with the time it next ticks, age_until =
  // t_i + age · T_i, so t_i need not be kept: Δ̃ = age for now < age_until, also before t_i
  // where Δ̃ is clamped to 1), its log f and log r, and when log r goes stale. The arrays are
  // padded to a multiple of 4 with loops that never tick, never go stale and score −infinity
  // or NaN (log r = −infinity), which never wins.
  struct Ranks {
    std::vector<TimeNs> age_until;
    std::vector<TimeNs> reliability_until;  // log_r is valid for now < reliability_until
    std::vector<Step> age;
    std::vector<DurationNs> period;         // T_i, the unit of its Δ̃
    std::vector<std::int64_t> log_f_base;   // where its table starts in log_f_
    std::vector<double> log_f;  // log f(age); −infinity where f's logarithm is NaN
    std::vector<double> log_r;  // log r; 0 and never stale for channel-unaware policies
    // RX^D and TX^P in the window, as of the last refresh and the events counted since.
    std::vector<std::size_t> window_data;
    std::vector<std::size_t> window_polls;
  };
  static constexpr TimeNs stale = std::numeric_limits<TimeNs>::min();

  void poll_next(TimeNs now, MacActions& out);
  // The policy's choice at `now`: select_cached for the ranking family, else its select().
  LoopId select_next(TimeNs now);
  // select(loop_views(now), *ranking_), without the views: the same scores from the same
  // arithmetic, the same tie-break (the lowest loop id; a NaN score counts as −infinity).
  // Each loop's log f(Δ̃) is kept for its Δ̃, and its log r until an event leaves the window
  // or one is added; a poll moves Δ̃ on by its ticks since the last poll, refreshes the stale
  // log r and adds the two (log r is 0 for a channel-unaware policy: the same order as log f
  // alone). Scalar, and on AVX2 with the same arithmetic four loops at a time.
  LoopId select_cached(TimeNs now);
  LoopId select_cached_avx2(TimeNs now);
  // Loop `index` moved on to `now` as the scan does it, on the scan's rare paths too: two
  // ticks or more (a division), a tick past the log-f table, a stale log r.
  void update_rank(std::size_t index, TimeNs now);
  // log r from the window at `now` (eq. channelrel), and when it goes stale.
  void refresh_reliability(std::size_t index, TimeNs now);
  // log f(Δ) for loop index + 1 at Δ = its age, from its table (grown on demand).
  double log_f(std::size_t index) {
    const auto age = static_cast<std::size_t>(ranks_.age[index]);
    if (age < log_f_entries_) return log_f_[static_cast<std::size_t>(ranks_.log_f_base[index]) + age];
    return log_f_slow(index);
  }
  double log_f_slow(std::size_t index);
  // log r = log((d + 1)/(p + 1)) (eq. channelrel), memoised: a function of two integers.
  double log_reliability(std::size_t data, std::size_t polls) {
    if ((data | polls) < log_r_dim_) {
      const double value = log_r_[(polls << log_r_shift_) | data];
      if (value == value) return value;  // NaN: not computed yet
    }
    return log_reliability_slow(data, polls);
  }
  double log_reliability_slow(std::size_t data, std::size_t polls);
  // After a poll sent to `loop` at `now` (TX^P + 1) or its data received (RX^D + 1). While
  // its log r is fresh, the counts beside it are the window's, so the event is added to them
  // (it leaves the window last of those held, so the next expiry stays, or is now + window
  // for an empty window): no refresh from the window until an event leaves it.
  void reliability_changed(LoopId loop, TimeNs now, bool poll) {
    if (!ranking_ || !ranking_->channel_aware) return;
    const std::size_t index = loop - 1U;
    if (now < ranks_.reliability_until[index]) {
      ++(poll ? ranks_.window_polls : ranks_.window_data)[index];
      ranks_.log_r[index] = log_reliability(ranks_.window_data[index], ranks_.window_polls[index]);
      if (ranks_.reliability_until[index] == std::numeric_limits<TimeNs>::max()) {
        ranks_.reliability_until[index] = now + reliability_.window();
      }
    } else {
      ranks_.reliability_until[index] = stale;
    }
    if (index_) index_->reliability_changed(loop);
  }

  PollingGatewayConfig config_;
  std::optional<RankingPolicy> ranking_;  // config_.policy->ranking(): the cached scorer's
  std::size_t loop_count_;
  std::vector<const ErrorModel*> error_models_;
  GatewayAgeTracker ages_;
  ChannelReliability reliability_;
  bool started_ = false;
  LoopId polled_loop_ = no_loop;
  TimeNs poll_time_ = 0;
  std::uint16_t next_sequence_ = 0;
  // Per loop (index loop − 1): 1 while its last poll timed out unanswered, so that its answer
  // counts as late (once).
  std::vector<std::uint8_t> timed_out_;
  Ranks ranks_;                               // a ranking policy's
  // The AVX2 scan's marks, a bit per loop (64 loops a word): loops off the lanes' path, and
  // of those the ones the lanes left untouched (two ticks or more) or that ticked past the
  // log-f table.
  struct OffPath {
    std::uint64_t any = 0;
    std::uint64_t several_ticks = 0;
    std::uint64_t past_table = 0;
  };
  std::vector<OffPath> off_path_;
  bool avx2_ = false;                         // avx2_scan()
  std::unique_ptr<GroupedRankingIndex> index_;  // a ranking policy from grouped_min_loops on
  std::uint64_t grouped_selections_ = 0;
  // Loops 1..N as views with only their ids, for a policy that does not read_views().
  std::vector<LoopView> loop_ids_;
  TimeNs last_select_ = std::numeric_limits<TimeNs>::min();
  // log f(Δ) by Δ = 0..log_f_entries_ − 1: one table for the age metric (log Δ), else one per
  // distinct error model (its log_mse or log_nmse), shared by the loops of that model. Table t
  // is log_f_[t · log_f_entries_ + Δ]; all grow together, and ranks_.log_f_base with them.
  std::vector<double> log_f_;
  std::size_t log_f_entries_ = 0;
  std::vector<const ErrorModel*> log_f_models_;  // per table; nullptr for the age metric
  std::vector<std::size_t> log_f_table_;         // per loop (index loop − 1): its table
  // log r by (polls, data), row-major with 2^log_r_shift_ columns; NaN: not computed yet.
  std::vector<double> log_r_;
  std::size_t log_r_shift_ = 0;
  std::size_t log_r_dim_ = 0;  // 2^log_r_shift_, or 0 before the first use
};

}  // namespace ncsmac::mac
