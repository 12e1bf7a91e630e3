// The GW of the polling protocols, WiFresh and polling MEF (pMEF) (paper, "WiFresh" and
// "Our Proposed Polling-based MEF Scheduler"). Asynchronous, without slots: the GW polls one
// loop at a time, the best by its RankingPolicy (wifresh(): eq. wifresh, pmef(): eq. polmef),
// and "immediately begins with the next polling procedure once the outstanding poll packet has
// been responded to by a data packet". A poll that is not answered within poll_timeout is given
// up and the next best loop is polled; it stays counted as a poll without data in
// ChannelReliability (eq. channelrel).
//
// Every data frame addressed to the GW is delivered and updates Δ̃ (GatewayAgeTracker) for
// loops 1..N, also one from a loop that was not polled (e.g. an answer after its timeout); only
// the answer to the outstanding poll counts as RX^D and triggers the next poll.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "ncsmac/control/error_model.hpp"
#include "ncsmac/mac/channel_reliability.hpp"
#include "ncsmac/mac/gateway_age_tracker.hpp"
#include "ncsmac/mac/gateway_mac.hpp"
#include "ncsmac/mac/ranking_policy.hpp"

namespace ncsmac::mac {

struct PollingGatewayConfig {
  RankingPolicy policy = pmef();               // wifresh() or pmef(metric), or any policy
  DurationNs poll_timeout = 8 * kMillisecond;  // > 0; the paper's poll round trip was < 1 slot
  DurationNs reliability_window = default_reliability_window;  // eq. channelrel: 0.5 s
};

class PollingGateway final : public GatewayMac {
 public:
  // loop_count 1..max_loop_id; sample_period T_s > 0 for Δ̃ (paper: 10 ms); error_models:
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
  std::uint64_t polls_sent() const { return polls_sent_; }
  std::uint64_t timeouts() const { return timeouts_; }

  // The views the policy ranks at `now` (index loop − 1), for inspection and tests.
  std::vector<LoopView> loop_views(TimeNs now) const;

 private:
  void poll_next(TimeNs now, MacActions& out);
  // select(loop_views(now), config_.policy), without the views: the same scores from the same
  // arithmetic. Each loop's score is cached with the times its inputs change next (Δ̃ ticks
  // every T_s after t_i; r changes when an event leaves the window or is added), so a poll
  // recomputes only the loops whose inputs changed and compares cached scores for the rest.
  // The logarithms of r = (d + 1)/(p + 1) and of Δ̃ are memoised (functions of integers).
  LoopId select_next(TimeNs now);
  double log_reliability(std::size_t data, std::size_t polls);
  double log_age(Step age);

  PollingGatewayConfig config_;
  std::size_t loop_count_;
  std::vector<const ErrorModel*> error_models_;
  GatewayAgeTracker ages_;
  ChannelReliability reliability_;
  bool started_ = false;
  LoopId polled_loop_ = no_loop;
  TimeNs poll_time_ = 0;
  std::uint16_t next_sequence_ = 0;
  std::uint64_t polls_sent_ = 0;
  std::uint64_t timeouts_ = 0;
  struct RankCache {
    TimeNs age_until = std::numeric_limits<TimeNs>::min();  // log_f valid for now < age_until
    TimeNs reliability_until = std::numeric_limits<TimeNs>::min();  // log_r likewise
    double log_f = 0.0;
    double log_r = 0.0;
    double score = 0.0;
  };
  std::vector<RankCache> rank_cache_;  // index loop − 1
  TimeNs last_select_ = std::numeric_limits<TimeNs>::min();
  std::vector<std::vector<double>> log_reliability_;  // [polls][data], NaN: not yet computed
  std::vector<double> log_age_;                       // [Δ̃], NaN: not yet computed
};

}  // namespace ncsmac::mac
