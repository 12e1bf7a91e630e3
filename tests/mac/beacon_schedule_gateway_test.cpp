// BeaconScheduleGateway (RR, MEF): beacons, schedules, deliveries; and, with
// BeaconScheduleNodes on a hand-driven perfect channel, the paper's RR and MEF behaviour.
#include "ncsmac/mac/beacon_schedule_gateway.hpp"

#include <gtest/gtest.h>

#include <map>
#include <memory>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "ncsmac/mac/beacon_schedule_node.hpp"
#include "ncsmac/mac/frame_schedule.hpp"
#include "ncsmac/mac/gateway_loop_views.hpp"
#include "ncsmac/mac/policy_registry.hpp"
#include "ncsmac/mac/ranked_policy.hpp"
#include "ncsmac/mac/round_robin_policy.hpp"

namespace ncsmac::mac {
namespace {

constexpr DurationNs ms = kMillisecond;

ErrorModel scalar_model(double a) {
  return ErrorModel(Matrix::Constant(1, 1, a), Matrix::Constant(1, 1, 1.0));
}

Frame data_frame(LoopId loop, Step generation_step, std::uint16_t sequence = 0) {
  return Frame{MacHeader{sequence, node_address(loop), gateway_address},
               Data{loop, static_cast<std::uint32_t>(generation_step), generation_step, {0.5}}};
}

const Beacon& only_beacon(const MacActions& out) {
  EXPECT_EQ(out.transmit.size(), 1u);
  EXPECT_TRUE(out.deliver.empty());
  return std::get<Beacon>(out.transmit.at(0).payload);
}

//   time (ms)  0                       199   200                  600  650           800
//   GW         B(seq 0, slot 0)              B(seq 1, slot 20)         B(seq 2, slot 60)
//                                 rx data 2 at 37 ms: delivered       (late timer: frames
//                                                                      at 400, 600 skipped
//                                                                      up to the one at 600)
TEST(BeaconScheduleGateway, SendsARoundRobinBeaconEveryFrame) {
  BeaconScheduleGateway gw(BeaconScheduleGatewayConfig{}, 3);
  EXPECT_EQ(gw.next_wakeup(), std::nullopt);
  MacActions out;
  gw.start(0, out);
  ASSERT_EQ(out.transmit.size(), 1u);
  EXPECT_EQ(out.transmit[0].header, (MacHeader{0, gateway_address, broadcast_address}));
  const Beacon& first = only_beacon(out);
  EXPECT_EQ(first.frame_length_slots, 20);
  EXPECT_EQ(first.slot_duration_us, 10'000u);
  EXPECT_EQ(first.slot_index, 0u);
  EXPECT_EQ(first.schedule, round_robin_schedule(0, 20, 3));
  EXPECT_EQ(first.schedule[0], 1);
  EXPECT_EQ(gw.next_wakeup(), 200 * ms);
  // Each slot granted counts as a poll for eq. channelrel: loop 1 has slots 0, 3, ..., 18.
  EXPECT_EQ(gw.channel_reliability().polls_in_window(1, 0), 7u);
  EXPECT_EQ(gw.channel_reliability().polls_in_window(3, 0), 6u);

  out.clear();
  gw.handle_frame(37 * ms, data_frame(2, 3), out);
  ASSERT_EQ(out.deliver.size(), 1u);
  EXPECT_EQ(out.deliver[0].loop_id, 2);
  EXPECT_TRUE(out.transmit.empty());
  EXPECT_EQ(gw.age_tracker().freshest_generation_step(2), 3);
  EXPECT_EQ(gw.age_tracker().estimated_age(2, 47 * ms), 2);
  EXPECT_EQ(gw.channel_reliability().data_in_window(2, 37 * ms), 1u);

  out.clear();
  gw.handle_timer(199 * ms, out);
  EXPECT_TRUE(out.empty());
  gw.handle_timer(200 * ms, out);
  EXPECT_EQ(out.transmit.at(0).header.sequence, 1);
  EXPECT_EQ(only_beacon(out).slot_index, 20u);
  EXPECT_EQ(only_beacon(out).schedule[0], 3);  // slot 20 → (20 mod 3) + 1
  EXPECT_EQ(gw.next_wakeup(), 400 * ms);

  out.clear();
  gw.handle_timer(650 * ms, out);
  EXPECT_EQ(out.transmit.at(0).header.sequence, 2);
  EXPECT_EQ(only_beacon(out).slot_index, 60u);
  EXPECT_EQ(gw.current_frame_first_slot(), 60u);
  EXPECT_EQ(gw.next_wakeup(), 800 * ms);
  EXPECT_EQ(gw.stats().beacons_sent, 3u);
}

TEST(BeaconScheduleGateway, IgnoresFramesThatAreNotDataForIt) {
  BeaconScheduleGateway gw(BeaconScheduleGatewayConfig{}, 2);
  MacActions out;
  gw.start(0, out);
  out.clear();
  Frame to_node = data_frame(1, 4);
  to_node.header.destination = node_address(2);
  gw.handle_frame(5 * ms, to_node, out);
  gw.handle_frame(5 * ms, Frame{MacHeader{}, Poll{1}}, out);
  EXPECT_TRUE(out.empty());
  // Not one of loops 1..2, from a stranger, or one node speaking for another loop: a forged
  // step 10^6 would freeze the loop's Δ̃ for good.
  gw.handle_frame(6 * ms, data_frame(9, 4), out);
  Frame stranger = data_frame(1, 1'000'000);
  stranger.header.source = 0x0100;
  gw.handle_frame(6 * ms, stranger, out);
  Frame other_node = data_frame(1, 1'000'000);
  other_node.header.source = node_address(2);
  gw.handle_frame(6 * ms, other_node, out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(gw.stats().frames_ignored, 2u);
  EXPECT_EQ(gw.stats().frames_rejected, 3u);
  EXPECT_EQ(gw.age_tracker().freshest_generation_step(1), std::nullopt);
  gw.handle_frame(7 * ms, data_frame(1, 4), out);
  EXPECT_EQ(out.deliver.size(), 1u);
}

// MEF with loops easy (A = 1.0), mid (1.1), hard (1.2), frames of 6 slots of 10 ms, nothing
// received:
//   time (ms)  0                            60
//   GW         B(slot 0): ages 1 1 1        B(slot 6): ages 7 7 7
//              schedule 1 3 2 1 3 2         schedule 3 2 1 3 2 1
// (ages and nMSEs as in frame_schedule_test; at 60 ms: hard nMSE(7) is largest, then mid
// nMSE(8) > easy 8, then easy 9 > hard 2.44, and so on).
TEST(BeaconScheduleGateway, MefSchedulesGreedilyFromTheEstimatedAges) {
  const ErrorModel easy = scalar_model(1.0);
  const ErrorModel mid = scalar_model(1.1);
  const ErrorModel hard = scalar_model(1.2);
  BeaconScheduleGatewayConfig config;
  config.frame_length_slots = 6;
  config.policy = std::make_shared<RankedPolicy>("mef", mef());
  BeaconScheduleGateway gw(config, 3, {&easy, &mid, &hard});
  MacActions out;
  gw.start(0, out);
  EXPECT_EQ(only_beacon(out).schedule, (Schedule{1, 3, 2, 1, 3, 2}));
  EXPECT_EQ(gw.next_wakeup(), 60 * ms);
  out.clear();
  gw.handle_timer(60 * ms, out);
  EXPECT_EQ(only_beacon(out).slot_index, 6u);
  EXPECT_EQ(only_beacon(out).schedule, (Schedule{3, 2, 1, 3, 2, 1}));
}

TEST(BeaconScheduleGateway, RejectsBadConfigs) {
  const ErrorModel easy = scalar_model(1.0);
  BeaconScheduleGatewayConfig mef_config;
  mef_config.policy = std::make_shared<RankedPolicy>("mef", mef());
  EXPECT_THROW(BeaconScheduleGateway(mef_config, 2), std::invalid_argument);
  EXPECT_THROW(BeaconScheduleGateway(mef_config, 2, {&easy, nullptr}), std::invalid_argument);
  EXPECT_NO_THROW(BeaconScheduleGateway(mef_config, 2, {&easy, &easy}));
  // Ranking by control cost needs models made with the weight M.
  const ErrorModel weighted(Matrix::Constant(1, 1, 1.0), Matrix::Constant(1, 1, 1.0),
                            Matrix::Constant(1, 1, 2.0));
  mef_config.policy = std::make_shared<RankedPolicy>("mef", mef(RankingMetric::control_cost));
  EXPECT_THROW(BeaconScheduleGateway(mef_config, 2, {&easy, &weighted}), std::invalid_argument);
  EXPECT_NO_THROW(BeaconScheduleGateway(mef_config, 2, {&weighted, &weighted}));
  mef_config.policy = std::make_shared<RankedPolicy>("mef", mef(RankingMetric::age));
  EXPECT_NO_THROW(BeaconScheduleGateway(mef_config, 2));
  EXPECT_THROW(BeaconScheduleGateway(BeaconScheduleGatewayConfig{}, 0), std::invalid_argument);
  BeaconScheduleGatewayConfig bad_slot;
  bad_slot.slot_duration = 1500;  // not whole microseconds
  EXPECT_THROW(BeaconScheduleGateway(bad_slot, 2), std::invalid_argument);
  BeaconScheduleGatewayConfig bad_frame;
  bad_frame.frame_length_slots = 0;
  EXPECT_THROW(BeaconScheduleGateway(bad_frame, 2), std::invalid_argument);
}

// A hand-driven network on a 1 ms grid: the GW, one BeaconScheduleNode per loop, a perfect
// channel (a beacon arrives 1 ms after it is sent, a data frame 3 ms), and plants that sample
// at 5 ms + ν·10 ms. Node grids therefore start at 1 ms: slot s covers [1 + 10 s, 11 + 10 s).
//
//   time (ms)  0    1        4    5          11       14   15        21 ...
//   GW         B0
//   nodes           B0 rx,                   slot 1:
//                   slot 0                   tx ν=0
//   GW                                                rx
//   plants                        sample ν=0                 ν=1
struct Network {
  struct InFlight {
    TimeNs arrival;
    Frame frame;
  };

  Network(BeaconScheduleGatewayConfig config, std::size_t loop_count,
          std::vector<const ErrorModel*> models, std::size_t round_robin_loop_count)
      : gw(config, loop_count, std::move(models)),
        delivered(loop_count),
        controller_freshest(loop_count, 0),
        aoi(loop_count) {
    for (std::size_t i = 1; i <= loop_count; ++i) {
      nodes.push_back(std::make_unique<BeaconScheduleNode>(
          static_cast<LoopId>(i), BeaconScheduleNodeConfig{round_robin_loop_count}));
    }
  }

  void send(TimeNs now, MacActions& out, DurationNs airtime, std::optional<LoopId> sender) {
    for (Frame& frame : out.transmit) {
      if (const auto* beacon = std::get_if<Beacon>(&frame.payload)) {
        for (std::size_t k = 0; k < beacon->schedule.size(); ++k) {
          scheduled[beacon->slot_index + k] = beacon->schedule[k];
        }
      } else if (sender) {
        // The slot of this transmission on the node grid, which starts 1 ms after the GW's.
        transmissions.emplace_back(static_cast<std::uint64_t>((now - ms) / (10 * ms)), *sender);
      }
      air.push_back({now + airtime, std::move(frame)});
    }
    for (const Data& d : out.deliver) {
      delivered[d.loop_id - 1].push_back(now);
      pending_controller.push_back(d);
    }
    out.clear();
  }

  void run(TimeNs end) {
    MacActions out;
    gw.start(0, out);
    send(0, out, ms, std::nullopt);
    for (TimeNs t = 0; t < end; t += ms) {
      std::vector<InFlight> arriving;
      for (const InFlight& f : air) {
        if (f.arrival == t) arriving.push_back(f);
      }
      std::erase_if(air, [t](const InFlight& f) { return f.arrival == t; });
      for (const InFlight& f : arriving) {
        if (f.frame.type() == FrameType::beacon) {
          for (auto& node : nodes) {
            node->handle_frame(t, f.frame, out);
            send(t, out, 3 * ms, node->loop());
          }
        } else {
          gw.handle_frame(t, f.frame, out);
          send(t, out, 0, std::nullopt);
        }
      }
      if ((t - 5 * ms) % (10 * ms) == 0 && t >= 5 * ms) {
        const Step nu = (t - 5 * ms) / (10 * ms);
        // The controller's AoI at its sampling instant ν (paper: Δ[t] = t − ν(t), ν(t) < t).
        for (const Data& d : pending_controller) {
          Step& freshest = controller_freshest[d.loop_id - 1];
          if (d.generation_step > freshest) freshest = d.generation_step;
        }
        pending_controller.clear();
        for (std::size_t i = 0; i < nodes.size(); ++i) {
          aoi[i].push_back(nu - controller_freshest[i]);
          nodes[i]->handle_update(
              t, Data{nodes[i]->loop(), static_cast<std::uint32_t>(nu), nu, {0.0}}, out);
        }
      }
      if (gw.next_wakeup() && *gw.next_wakeup() <= t) {
        gw.handle_timer(t, out);
        send(t, out, ms, std::nullopt);
      }
      for (auto& node : nodes) {
        if (node->next_wakeup() && *node->next_wakeup() <= t) {
          node->handle_timer(t, out);
          send(t, out, 3 * ms, node->loop());
        }
      }
    }
  }

  BeaconScheduleGateway gw;
  std::vector<std::unique_ptr<BeaconScheduleNode>> nodes;
  std::vector<InFlight> air;
  std::map<std::uint64_t, LoopId> scheduled;  // slot → loop, from every beacon sent
  std::vector<std::pair<std::uint64_t, LoopId>> transmissions;  // (slot, loop) of data frames
  std::vector<std::vector<TimeNs>> delivered;                   // per loop: GW delivery times
  std::vector<Data> pending_controller;   // delivered, not yet seen by the controller
  std::vector<Step> controller_freshest;  // ν(t), 0 at the start (x[0] is known)
  std::vector<std::vector<Step>> aoi;     // per loop: Δ[ν] at each sampling instant ν
};

// RR with a perfect channel (paper eq. roundrobin_aoi): every loop is served once every N
// slots, its AoI runs 1, 2, ..., N, and its mean over any N consecutive steps is (N + 1)/2.
// N = 3, 7, 15 do not divide the 20-slot frame, so the order must carry across frames.
TEST(BeaconScheduleGateway, RoundRobinGivesPeriodNAndMeanAoiHalfNPlusOne) {
  for (const std::size_t n : {3u, 7u, 15u}) {
    Network net(BeaconScheduleGatewayConfig{}, n, {}, n);
    net.run(3000 * ms);
    for (const auto& [slot, loop] : net.transmissions) {
      EXPECT_EQ(net.scheduled.at(slot), loop) << "N = " << n << ", slot " << slot;
    }
    for (std::size_t i = 0; i < n; ++i) {
      const auto& times = net.delivered[i];
      ASSERT_GT(times.size(), 3000 / (10 * n) - 2) << "N = " << n << ", loop " << i + 1;
      for (std::size_t k = 1; k < times.size(); ++k) {
        EXPECT_EQ(times[k] - times[k - 1], static_cast<DurationNs>(n) * 10 * ms);
      }
      // Steps 100 .. 100 + 10N − 1: ten whole periods.
      Step sum = 0;
      for (std::size_t t = 100; t < 100 + 10 * n; ++t) sum += net.aoi[i].at(t);
      EXPECT_DOUBLE_EQ(static_cast<double>(sum) / static_cast<double>(10 * n),
                       static_cast<double>(n + 1) / 2.0)
          << "N = " << n << ", loop " << i + 1;
    }
  }
}

// MEF with the paper's 15 scalar loops (classes easy, mid, hard in repeating order) and a
// perfect channel for 10 s: the hard class gets the most slots, the easy one the fewest (paper,
// Fig. "fractions"). The run is deterministic; the greedy rule alone gives about 1 : 4 : 6
// (181 : 727 : 1092 over 2000 slots), so the strict order below has a wide margin.
TEST(BeaconScheduleGateway, MefGivesTheHardClassMoreSlots) {
  const ErrorModel easy = scalar_model(1.0);
  const ErrorModel mid = scalar_model(1.1);
  const ErrorModel hard = scalar_model(1.2);
  std::vector<const ErrorModel*> models;
  for (std::size_t i = 0; i < 15; ++i) {
    models.push_back(i % 3 == 0 ? &easy : i % 3 == 1 ? &mid : &hard);
  }
  BeaconScheduleGatewayConfig config;
  config.policy = std::make_shared<RankedPolicy>("mef", mef());
  Network net(config, 15, models, 0);
  net.run(10'000 * ms);
  for (const auto& [slot, loop] : net.transmissions) {
    EXPECT_EQ(net.scheduled.at(slot), loop) << "slot " << slot;
  }
  std::size_t per_class[3] = {0, 0, 0};
  for (std::size_t i = 0; i < 15; ++i) per_class[i % 3] += net.delivered[i].size();
  EXPECT_GT(per_class[2], 2 * per_class[0]);
  EXPECT_GT(per_class[1], per_class[0]);
  EXPECT_GT(per_class[2], per_class[1]);
  EXPECT_GT(per_class[0] + per_class[1] + per_class[2], 990u);  // nearly every slot used
}

TEST(BeaconScheduleGateway, RunsAreDeterministic) {
  const ErrorModel easy = scalar_model(1.0);
  const ErrorModel hard = scalar_model(1.2);
  BeaconScheduleGatewayConfig config;
  config.policy = std::make_shared<RankedPolicy>("mef", mef());
  Network a(config, 4, {&easy, &hard, &easy, &hard}, 0);
  Network b(config, 4, {&easy, &hard, &easy, &hard}, 0);
  a.run(2000 * ms);
  b.run(2000 * ms);
  EXPECT_EQ(a.transmissions, b.transmissions);
  EXPECT_EQ(a.scheduled, b.scheduled);
  EXPECT_EQ(a.aoi, b.aoi);
}

// The counterpart of RunsAreDeterministic: the schedule follows the GW's inputs, so a GW that
// scheduled in a fixed order whatever the loops' error models (MEF ranks by them) or policy
// (here round robin, the default) fails here.
TEST(BeaconScheduleGateway, RunsDifferWhenAnInputDiffers) {
  const ErrorModel easy = scalar_model(1.0);
  const ErrorModel hard = scalar_model(1.2);
  BeaconScheduleGatewayConfig config;
  config.policy = std::make_shared<RankedPolicy>("mef", mef());
  Network reference(config, 4, {&easy, &hard, &easy, &hard}, 0);
  Network swapped_models(config, 4, {&hard, &easy, &easy, &hard}, 0);
  Network other_policy(BeaconScheduleGatewayConfig{}, 4, {&easy, &hard, &easy, &hard}, 0);
  for (Network* net : {&reference, &swapped_models, &other_policy}) {
    net->run(2000 * ms);
    EXPECT_GT(net->scheduled.size(), 100u);
  }
  EXPECT_NE(reference.scheduled, swapped_models.scheduled);
  EXPECT_NE(reference.scheduled, other_policy.scheduled);
}

// Round robin as a policy continues eq. roundrobin across frames and over skipped frames: the
// beacon of the frame with first slot s carries round_robin_schedule(s, ...).
TEST(BeaconScheduleGateway, RoundRobinPolicyContinuesAcrossSkippedFrames) {
  BeaconScheduleGatewayConfig config;
  config.frame_length_slots = 7;
  config.policy = std::make_shared<RoundRobinPolicy>();
  BeaconScheduleGateway gw(config, 4);
  MacActions out;
  gw.start(0, out);
  EXPECT_EQ(only_beacon(out).schedule, round_robin_schedule(0, 7, 4));
  for (const TimeNs late : {70 * ms, 300 * ms, 355 * ms, 1000 * ms}) {
    out.clear();
    gw.handle_timer(late, out);
    const Beacon& beacon = only_beacon(out);
    EXPECT_EQ(beacon.schedule, round_robin_schedule(beacon.slot_index, 7, 4))
        << "slot " << beacon.slot_index;
  }
  EXPECT_EQ(gw.current_frame_first_slot(), 98u);
}

// Any registered policy drives the beacon schedule: max_age (the oldest estimated update
// first, channel-unaware) from equal ages cycles 1 2 3 like MEF on age alone. After loop 2's
// update at 15 ms the frame at 60 ms starts from ages 7 5 7:
//   slot  0      1      2      3      4      5
//   ages  7 5 7  1 6 8  2 7 1  3 1 2  1 2 3  2 3 1
//   →     1      3      2      1      3      2     (ties to the lowest id)
TEST(BeaconScheduleGateway, TakesAnyRegisteredPolicy) {
  BeaconScheduleGatewayConfig config;
  config.frame_length_slots = 6;
  config.policy = make_policy("max_age");
  BeaconScheduleGateway gw(config, 3);
  MacActions out;
  gw.start(0, out);
  EXPECT_EQ(only_beacon(out).schedule, (Schedule{1, 2, 3, 1, 2, 3}));
  out.clear();
  gw.handle_frame(15 * ms, data_frame(2, 1), out);
  out.clear();
  gw.handle_timer(60 * ms, out);
  EXPECT_EQ(gw.age_tracker().estimated_age(2, 60 * ms), 5);
  EXPECT_EQ(only_beacon(out).schedule, (Schedule{1, 3, 2, 1, 3, 2}));
}

// What the policy hears: each beacon's schedule, and every delivered update of loops 1..N.
TEST(BeaconScheduleGateway, FeedsThePolicyItsFeedback) {
  class Recording final : public SchedulingPolicy {
   public:
    std::string_view name() const override { return "recording"; }
    LoopId select(TimeNs, std::uint64_t grant, std::span<const LoopView> loops) override {
      grants.push_back(grant);
      return loops[grant % loops.size()].loop;
    }
    void on_update_delivered(TimeNs now, LoopId loop) override { delivered.push_back({now, loop}); }
    void on_schedule_broadcast(TimeNs now, std::uint64_t first_slot,
                               std::span<const LoopId> schedule) override {
      broadcasts.push_back({now, first_slot, {schedule.begin(), schedule.end()}});
    }
    struct Broadcast {
      TimeNs now;
      std::uint64_t first_slot;
      std::vector<LoopId> schedule;
      bool operator==(const Broadcast&) const = default;
    };
    std::vector<std::uint64_t> grants;
    std::vector<std::pair<TimeNs, LoopId>> delivered;
    std::vector<Broadcast> broadcasts;
  };
  const auto policy = std::make_shared<Recording>();
  BeaconScheduleGatewayConfig config;
  config.frame_length_slots = 3;
  config.policy = policy;
  BeaconScheduleGateway gw(config, 2);
  MacActions out;
  gw.start(0, out);
  gw.handle_frame(5 * ms, data_frame(2, 0), out);
  gw.handle_frame(6 * ms, data_frame(3, 0), out);  // not a loop of this network
  gw.handle_timer(95 * ms, out);                   // frames 1 and 2 skipped
  EXPECT_EQ(policy->grants, (std::vector<std::uint64_t>{0, 1, 2, 9, 10, 11}));
  EXPECT_EQ(policy->delivered, (std::vector<std::pair<TimeNs, LoopId>>{{5 * ms, 2}}));
  EXPECT_EQ(policy->broadcasts,
            (std::vector<Recording::Broadcast>{{0, 0, {1, 2, 1}}, {95 * ms, 9, {2, 1, 2}}}));
}

// RR, N = 2, 2 slots of 10 ms: beacons at 0 and 20 ms; between them one data frame of each
// loop, and frames that are not the GW's (ignored) or from unknown sources (rejected).
TEST(BeaconScheduleGateway, CountsBeaconsAndRejectsDataFromUnknownSources) {
  BeaconScheduleGatewayConfig config;
  config.frame_length_slots = 2;
  BeaconScheduleGateway gw(config, 2);
  MacActions out;
  gw.start(0, out);
  out.clear();
  gw.handle_frame(1 * ms, data_frame(1, 0), out);
  gw.handle_frame(11 * ms, data_frame(2, 1), out);
  EXPECT_EQ(out.deliver.size(), 2u);
  out.clear();
  gw.handle_frame(12 * ms, data_frame(no_loop, 1), out);
  gw.handle_frame(12 * ms, data_frame(3, 1), out);  // N = 2
  Frame from_node_1 = data_frame(2, 1);
  from_node_1.header.source = node_address(1);
  gw.handle_frame(12 * ms, from_node_1, out);
  Frame to_node_1 = data_frame(2, 1);
  to_node_1.header.destination = node_address(1);
  gw.handle_frame(12 * ms, to_node_1, out);
  gw.handle_frame(12 * ms, Frame{MacHeader{0, gateway_address, broadcast_address}, Beacon{}}, out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(gw.age_tracker().freshest_generation_step(2), 1);
  gw.handle_timer(20 * ms, out);
  MacStats expected;
  expected.beacons_sent = 2;
  expected.frames_received = 7;
  expected.frames_rejected = 3;
  expected.frames_ignored = 2;
  EXPECT_EQ(gw.stats(), expected);
}

// MEF by age on the beacon schedule, loop 1 at T_1 = 10 ms, loop 2 at T_2 = 20 ms, slots of
// 10 ms: the schedule predicts each Δ̃ in its loop's own periods, so loop 2 ages one step every
// two slots and gets every third slot; with both counted in 10 ms they alternate.
//   slot (time ms)   0     1 (10)  2 (20)  3 (30)  4 (40)  5 (50)
//   predicted Δ̃ 1    1     1       1       2       1       1
//   predicted Δ̃ 2    1     1       2       1       1       2
//   schedule         1     1       2       1       1       2
//   (T_s for both)   1     2       1       2       1       2
TEST(BeaconScheduleGateway, PredictsEachLoopsAgeInItsOwnPeriods) {
  const auto first_schedule = [](std::vector<DurationNs> periods) {
    BeaconScheduleGatewayConfig config;
    config.frame_length_slots = 6;
    config.policy = std::make_shared<RankedPolicy>("mef", mef(RankingMetric::age));
    config.loop_sample_periods = std::move(periods);
    BeaconScheduleGateway gw(config, 2);
    MacActions out;
    gw.start(0, out);
    return only_beacon(out).schedule;
  };
  EXPECT_EQ(first_schedule({10 * ms, 20 * ms}), (Schedule{1, 1, 2, 1, 1, 2}));
  EXPECT_EQ(first_schedule({}), (Schedule{1, 2, 1, 2, 1, 2}));
  EXPECT_EQ(first_schedule({10 * ms, 10 * ms}), (Schedule{1, 2, 1, 2, 1, 2}));
}

// The prediction from the tracker's arrivals: loop 2 (20 ms) heard at 5 ms, loop 1 (10 ms)
// never; the frame starts at 30 ms.
//   slot (time ms)   0 (30)  1 (40)  2 (50)  3 (60)
//   predicted Δ̃ 1    4       1       2       1
//   predicted Δ̃ 2    2       2       1       1
//   schedule         1       2       1       1 (a tie: the lower id)
TEST(BeaconScheduleGateway, PredictsFromTheLastArrivalOfEachLoop) {
  GatewayAgeTracker ages(std::vector<DurationNs>{10 * ms, 20 * ms});
  ASSERT_TRUE(ages.on_data(5 * ms, 2, 0));
  RankedPolicy policy("mef", mef(RankingMetric::age));
  std::vector<LoopView> views{LoopView{1, ages.estimated_age(1, 30 * ms)},
                              LoopView{2, ages.estimated_age(2, 30 * ms)}};
  EXPECT_EQ(views[0].estimated_age, 4);
  EXPECT_EQ(views[1].estimated_age, 2);
  EXPECT_EQ(greedy_schedule(views, 4, policy, 30 * ms, 0, ages, 10 * ms), (Schedule{1, 2, 1, 1}));
}

// From grouped_min_loops loops on the gateway schedules a ranking policy through its
// GroupedRankingIndex: every beacon carries the schedule greedy_schedule builds from the
// views of a tracker and a ChannelReliability fed the same events (random deliveries, fresh,
// repeated and lost, some from loops not scheduled; two classes of models and two periods;
// skipped frames), for MEF, pMEF and WiFresh on beacons.
TEST(BeaconScheduleGateway, GroupedSchedulesAreTheViewsSchedules) {
  const ErrorModel easy = scalar_model(1.0);
  const ErrorModel hard = scalar_model(1.2);
  constexpr std::size_t loops = 100;
  std::vector<const ErrorModel*> models;
  std::vector<DurationNs> periods;
  for (std::size_t i = 0; i < loops; ++i) {
    models.push_back(i % 3 == 0 ? &hard : &easy);
    periods.push_back(i % 4 == 0 ? 20 * ms : 10 * ms);
  }
  const RankingPolicy policies[] = {mef(), pmef(), wifresh()};
  std::uint64_t seed = 7;
  for (const RankingPolicy& ranking : policies) {
    SCOPED_TRACE(name(ranking.metric) + std::string(ranking.channel_aware ? " r" : ""));
    BeaconScheduleGatewayConfig config;
    config.policy = std::make_shared<RankedPolicy>("ranked", ranking);
    config.loop_sample_periods = periods;
    config.reliability_window = 300 * ms;
    BeaconScheduleGateway gw(config, loops, models);
    GatewayAgeTracker ages(periods);
    ChannelReliability reliability(loops, config.reliability_window);
    RankedPolicy reference("ranked", ranking);
    std::mt19937_64 rng(seed++);
    std::vector<Step> newest(loops, 0);
    const DurationNs frame = 20 * config.slot_duration;
    MacActions out;
    TimeNs now = 0;
    gw.start(now, out);
    std::uint64_t beacons = 0;
    for (int f = 0; f < 300 && !testing::Test::HasFailure(); ++f) {
      const TimeNs frame_start = now;
      const std::vector<LoopView> views = gateway_loop_views(now, ages, reliability, models);
      const Schedule expected =
          greedy_schedule(views, 20, reference, now, gw.current_frame_first_slot(), ages, 10 * ms);
      ASSERT_EQ(only_beacon(out).schedule, expected) << "frame " << f;
      for (LoopId loop : expected) reliability.on_poll_sent(now, loop);
      ++beacons;
      // Data in the frame's slots: most scheduled loops answer, some others send too.
      for (std::size_t k = 0; k < 20; ++k) {
        out.clear();
        now = frame_start + static_cast<TimeNs>(k) * config.slot_duration + 3 * ms;
        const LoopId loop = rng() % 5 == 0 ? static_cast<LoopId>(1 + rng() % loops) : expected[k];
        if (rng() % 4 == 0) continue;  // lost
        const Step nu = rng() % 6 == 0 ? newest[loop - 1] : newest[loop - 1] + 1;
        newest[loop - 1] = std::max(newest[loop - 1], nu);
        gw.handle_frame(now, data_frame(loop, nu), out);
        ages.on_data(now, loop, nu);
        reliability.on_data_received(now, loop);
      }
      out.clear();
      // The next frame's start, or now and then one later (a skipped frame).
      now = frame_start + (rng() % 10 == 0 ? 2 : 1) * frame;
      gw.handle_timer(now, out);
    }
    EXPECT_EQ(beacons, 300u);
    EXPECT_GT(gw.grouped_schedules(), 200u);
  }
}

}  // namespace
}  // namespace ncsmac::mac
