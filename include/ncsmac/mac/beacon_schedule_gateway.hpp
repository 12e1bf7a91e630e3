// The GW of the beacon-scheduled protocols, round robin (RR) and maximum error first (MEF)
// (paper, "Contention-free Protocols" and "Synchronization"). Time is cut into frames of
// `frame_length_slots` slots; at the start of every frame the GW broadcasts a beacon with the
// frame's first absolute slot index, the slot duration, the frame length and the frame's
// schedule (one loop per slot). Every slot is a data slot: the beacon opens slot 0 and the
// loop scheduled there sends once it has heard it.
//
//   schedule = RoundRobinSchedule  eq. roundrobin, continuing across frames
//   schedule = RankedSchedule      greedy_schedule() of the policy over predicted ages (MEF:
//                                  mef(); any RankingPolicy works)
//
// Every data frame from a node of loops 1..N (is_from_a_node_of, mac/gateway_mac.hpp) is
// delivered and updates the GatewayAgeTracker (Δ̃) and ChannelReliability. For the latter, each slot given to a loop counts
// as one poll sent at the beacon's time, so a channel-aware policy sees r = (RX + 1)/(grants + 1).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <variant>
#include <vector>

#include "ncsmac/control/error_model.hpp"
#include "ncsmac/mac/channel_reliability.hpp"
#include "ncsmac/mac/gateway_age_tracker.hpp"
#include "ncsmac/mac/gateway_mac.hpp"
#include "ncsmac/mac/time_contract.hpp"
#include "ncsmac/mac/ranking_policy.hpp"

namespace ncsmac::mac {

// eq. roundrobin.
struct RoundRobinSchedule {};
// Greedy per slot by `policy` (eq. mef with mef(); default metric nMSE, eq. normalizedMSE).
struct RankedSchedule {
  RankingPolicy policy = mef();
};
using ScheduleKind = std::variant<RoundRobinSchedule, RankedSchedule>;

struct BeaconScheduleGatewayConfig {
  std::uint16_t frame_length_slots = 20;         // 1..max_frame_length_slots (paper: 20)
  DurationNs slot_duration = 10 * kMillisecond;  // whole µs, ≥ 1 µs (paper: 10 ms)
  ScheduleKind schedule = RoundRobinSchedule{};
  DurationNs sample_period = 10 * kMillisecond;  // T_s of Δ̃ (paper: = slot duration)
  DurationNs reliability_window = default_reliability_window;  // eq. channelrel: 0.5 s
};

class BeaconScheduleGateway final : public GatewayMac {
 public:
  // loop_count 1..max_loop_id. error_models: empty, or one per loop (index loop − 1), each
  // non-null when a ranked schedule uses the mse or nmse metric. The models must outlive the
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
  const std::vector<LoopId>& current_schedule() const { return schedule_; }
  std::uint64_t current_frame_first_slot() const {
    return frame_index_ * config_.frame_length_slots;
  }
  std::uint64_t beacons_sent() const { return beacons_sent_; }

 private:
  CallTimeCheck time_;  // now never decreases between calls (mac/time_contract.hpp)
  DurationNs frame_duration() const { return config_.slot_duration * config_.frame_length_slots; }
  void send_beacon(TimeNs now, MacActions& out);

  BeaconScheduleGatewayConfig config_;
  std::size_t loop_count_;
  std::vector<const ErrorModel*> error_models_;
  GatewayAgeTracker ages_;
  ChannelReliability reliability_;
  bool started_ = false;
  TimeNs frame_start_ = 0;  // of the frame of the last beacon
  std::uint64_t frame_index_ = 0;
  std::vector<LoopId> schedule_;
  std::uint16_t next_sequence_ = 0;
  std::uint64_t beacons_sent_ = 0;
};

}  // namespace ncsmac::mac
