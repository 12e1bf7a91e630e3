// The GW of the beacon-scheduled protocols, round robin (RR) and maximum error first (MEF)
// (paper, "Contention-free Protocols" and "Synchronization"). Time is cut into frames of
// `frame_length_slots` slots; at the start of every frame the GW broadcasts a beacon with the
// frame's first absolute slot index, the slot duration, the frame length and the frame's
// schedule (one loop per slot). Every slot is a data slot: the beacon opens slot 0 and the
// loop scheduled there sends once it has heard it.
//
// The schedule comes from a SchedulingPolicy asked slot by slot over predicted views
// (greedy_schedule, mac/frame_schedule.hpp): RoundRobinPolicy gives eq. roundrobin, continuing
// across frames; RankedPolicy with mef() gives MEF (eq. mef); any registered policy works.
//
// Every data frame from a node of loops 1..N (is_from_a_node_of, mac/gateway_mac.hpp) is
// delivered and updates the GatewayAgeTracker (Δ̃) and ChannelReliability; any other data frame
// is rejected (MacStats::frames_rejected), not delivered. For
// ChannelReliability, each slot given to a loop counts as one poll sent at the beacon's time, so a
// channel-aware policy sees r = (RX + 1)/(grants + 1).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "ncsmac/control/error_model.hpp"
#include "ncsmac/mac/channel_reliability.hpp"
#include "ncsmac/mac/gateway_age_tracker.hpp"
#include "ncsmac/mac/gateway_mac.hpp"
#include "ncsmac/mac/grouped_ranking_index.hpp"
#include "ncsmac/mac/round_robin_policy.hpp"
#include "ncsmac/mac/scheduling_policy.hpp"
#include "ncsmac/mac/time_contract.hpp"

namespace ncsmac::mac {

struct BeaconScheduleGatewayConfig {
  std::uint16_t frame_length_slots = 20;         // 1..max_frame_length_slots (paper: 20)
  DurationNs slot_duration = 10 * kMillisecond;  // whole µs, ≥ 1 µs (paper: 10 ms)
  // Non-null. A policy may keep state: give each gateway its own (policy_registry.hpp).
  std::shared_ptr<SchedulingPolicy> policy = std::make_shared<RoundRobinPolicy>();
  DurationNs sample_period = 10 * kMillisecond;  // T_s of Δ̃ (paper: = slot duration)
  // Each loop's own period T_i, the unit of its Δ̃ (index loop − 1); empty: every loop at
  // sample_period. The schedule predicts Δ̃ as if a slot lasted sample_period (the paper's
  // one slot per sampling period; with per-loop periods the shortest one).
  std::vector<DurationNs> loop_sample_periods{};
  DurationNs reliability_window = default_reliability_window;  // eq. channelrel: 0.5 s
};

class BeaconScheduleGateway final : public GatewayMac {
 public:
  // loop_count 1..max_loop_id. error_models: empty, or one per loop (index loop − 1), each
  // non-null when the policy needs_error_models(). The models must outlive the
  // gateway. std::invalid_argument for a bad config.
  BeaconScheduleGateway(BeaconScheduleGatewayConfig config, std::size_t loop_count,
                        std::vector<const ErrorModel*> error_models = {});

  // Sends the beacon of frame 0 (slot 0 starts at `now`); later frames start every
  // frame_length_slots · slot_duration after it.
  void start(TimeNs now, MacActions& out) override;
  void handle_frame(TimeNs now, const Frame& frame, MacActions& out) override;
  // At or after the next frame's start: sends its beacon. If the runtime is late by whole
  // frames, those frames are skipped (no beacon is sent for a frame that already ended).
  void handle_timer(TimeNs now, MacActions& out) override;
  // The next frame's start; nullopt before start().
  std::optional<TimeNs> next_wakeup() const override;

  const BeaconScheduleGatewayConfig& config() const { return config_; }
  const GatewayAgeTracker& age_tracker() const { return ages_; }
  const ChannelReliability& channel_reliability() const { return reliability_; }
  // The schedule of the last beacon sent, and the absolute index of that frame's first slot.
  const Schedule& current_schedule() const { return schedule_; }
  std::uint64_t current_frame_first_slot() const {
    return frame_index_ * config_.frame_length_slots;
  }

  // The index pays for its upkeep from 32 loops on (MEF on the lab preset: fewer instructions
  // than the views' ranking at 32 loops, more at 15), and a frame asks it while it beats the
  // views' ranking (GroupedRankingIndex::beats_scan; bench/README.md, issue 17, session of
  // 2026-12-24).
  static constexpr std::size_t grouped_min_loops = 32;
  // Frames the index scheduled (the others ranked the views), for tests and benchmarks.
  std::uint64_t grouped_schedules() const { return grouped_schedules_; }

 private:
  CallTimeCheck time_;  // now never decreases between calls (mac/time_contract.hpp)
  DurationNs frame_duration() const { return config_.slot_duration * config_.frame_length_slots; }
  void send_beacon(TimeNs now, MacActions& out);
  // schedule_ from index_ (its reliabilities refreshed at `now`); false when the scan is
  // cheaper (too many groups) or the index cannot tell.
  bool schedule_with_index(TimeNs now);

  BeaconScheduleGatewayConfig config_;
  std::size_t loop_count_;
  std::vector<const ErrorModel*> error_models_;
  GatewayAgeTracker ages_;
  ChannelReliability reliability_;
  bool started_ = false;
  TimeNs frame_start_ = 0;  // of the frame of the last beacon
  std::uint64_t frame_index_ = 0;
  Schedule schedule_;
  std::vector<LoopView> loop_ids_;            // loops 1..N with default views, for !reads_views()
  std::unique_ptr<GroupedRankingIndex> index_;  // a ranking policy from grouped_min_loops on
  std::uint64_t grouped_schedules_ = 0;
  std::uint16_t next_sequence_ = 0;
};

}  // namespace ncsmac::mac
