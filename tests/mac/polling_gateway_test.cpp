// PollingGateway (WiFresh, pMEF): one outstanding poll, the next poll at once on the answer,
// the next best loop after a timeout. T_s = 10 ms, poll timeout 8 ms.
#include "ncsmac/mac/polling_gateway.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <random>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "ncsmac/core/cpu_features.hpp"
#include "ncsmac/mac/gateway_loop_views.hpp"
#include "ncsmac/mac/policy_registry.hpp"
#include "ncsmac/mac/polling_node.hpp"
#include "ncsmac/mac/round_robin_policy.hpp"
#include "same_update.hpp"

namespace ncsmac::mac {
namespace {

constexpr DurationNs ms = kMillisecond;

// The ranking family's policy with these parameters (what the registry builds for wifresh,
// mef, pmef and max_age).
std::shared_ptr<SchedulingPolicy> ranked(RankingPolicy ranking) {
  return std::make_shared<RankedPolicy>("ranked", ranking);
}

ErrorModel scalar_model(double a) {
  return ErrorModel(Matrix::Constant(1, 1, a), Matrix::Constant(1, 1, 1.0));
}

Frame data_frame(LoopId loop, Step nu) {
  return Frame{MacHeader{0, node_address(loop), gateway_address},
               Data{loop, static_cast<std::uint32_t>(nu), nu, {0.0}}};
}

// The one poll in `out`: its loop, after checking the header.
LoopId polled(const MacActions& out, std::uint16_t sequence) {
  EXPECT_EQ(out.transmit.size(), 1u);
  const Frame& frame = out.transmit.at(0);
  const LoopId loop = std::get<Poll>(frame.payload).loop_id;
  EXPECT_EQ(frame.header, (MacHeader{sequence, gateway_address, node_address(loop)}));
  return loop;
}

// WiFresh, N = 2:
//   time (ms)  10                13                   16                 24
//   GW         P(1): Δ̃ 2 2 tie   rx 1 → P(2):         rx 2 → P(1):       timeout → P(1):
//                                Δ̃ 1 vs 2             Δ̃ 1 1, r 1 1 tie   r1·Δ̃1 = 2/3·2 = 4/3
//                                                                        r2·Δ̃2 = 1·1
//   wakeups    18                21                   24                 32
TEST(PollingGateway, PollsTheNextLoopAsSoonAsTheAnswerArrives) {
  PollingGateway gw(PollingGatewayConfig{ranked(wifresh())}, 2, 10 * ms);
  EXPECT_EQ(gw.next_wakeup(), std::nullopt);
  MacActions out;
  gw.start(10 * ms, out);
  EXPECT_EQ(polled(out, 0), 1);
  EXPECT_EQ(gw.next_wakeup(), 18 * ms);

  out.clear();
  gw.handle_frame(13 * ms, data_frame(1, 0), out);
  ASSERT_EQ(out.deliver.size(), 1u);
  EXPECT_EQ(out.deliver[0].loop_id, 1);
  EXPECT_EQ(polled(out, 1), 2);
  EXPECT_EQ(gw.next_wakeup(), 21 * ms);

  out.clear();
  gw.handle_frame(16 * ms, data_frame(2, 1), out);
  EXPECT_EQ(out.deliver.size(), 1u);
  EXPECT_EQ(polled(out, 2), 1);
  EXPECT_EQ(gw.next_wakeup(), 24 * ms);

  out.clear();
  gw.handle_timer(24 * ms - 1, out);
  EXPECT_TRUE(out.empty());
  gw.handle_timer(24 * ms, out);
  EXPECT_TRUE(out.deliver.empty());
  EXPECT_EQ(polled(out, 3), 1);
  EXPECT_EQ(gw.stats().poll_timeouts, 1u);
  EXPECT_EQ(gw.stats().polls_sent, 4u);
  EXPECT_EQ(gw.channel_reliability().polls_in_window(1, 24 * ms), 3u);
  EXPECT_EQ(gw.channel_reliability().data_in_window(1, 24 * ms), 1u);
  EXPECT_EQ(gw.next_wakeup(), 32 * ms);
}

// Timeout, N = 2, WiFresh:
//   time (ms)  10            18
//   GW         P(1)          no answer: r1 = 1/2, Δ̃1 = 2 → 1;  r2 = 1, Δ̃2 = 2 → 2: P(2)
//                                                 19: late answer of loop 1: delivered, no poll
TEST(PollingGateway, TimeoutPollsTheNextBestLoop) {
  PollingGateway gw(PollingGatewayConfig{ranked(wifresh())}, 2, 10 * ms);
  MacActions out;
  gw.start(10 * ms, out);
  out.clear();
  gw.handle_timer(18 * ms, out);
  EXPECT_EQ(polled(out, 1), 2);
  EXPECT_EQ(gw.polled_loop(), 2);
  EXPECT_DOUBLE_EQ(gw.channel_reliability().reliability(1, 18 * ms), 0.5);

  out.clear();
  gw.handle_frame(19 * ms, data_frame(1, 0), out);
  EXPECT_EQ(out.deliver.size(), 1u);
  EXPECT_TRUE(out.transmit.empty());
  EXPECT_EQ(gw.age_tracker().freshest_generation_step(1), 0);
  EXPECT_EQ(gw.channel_reliability().data_in_window(1, 19 * ms), 0u);  // not RX of a poll
  EXPECT_EQ(gw.next_wakeup(), 26 * ms);
}

// WiFresh picks max r·Δ̃ (eq. wifresh) while no poll is answered:
//   time (ms)  0              8                   16                  24
//   GW         P(1)           timeout             timeout             timeout
//   r1·Δ̃1      1·1            1/2·1               1/2·2 = 1           1/3·3 = 1
//   r2·Δ̃2      1·1            1·1                 1/2·2 = 1           1/2·3 = 1.5
//   next       (tie) 1        2                   (tie) 1             2
TEST(PollingGateway, WiFreshPrefersTheHigherReliabilityTimesAge) {
  PollingGateway gw(PollingGatewayConfig{ranked(wifresh())}, 2, 10 * ms);
  MacActions out;
  gw.start(0, out);
  EXPECT_EQ(polled(out, 0), 1);
  out.clear();
  gw.handle_timer(8 * ms, out);
  EXPECT_EQ(polled(out, 1), 2);
  out.clear();
  gw.handle_timer(16 * ms, out);
  EXPECT_EQ(polled(out, 2), 1);
  const std::vector<LoopView> views = gw.loop_views(24 * ms);
  EXPECT_EQ(views[0].estimated_age, 3);
  EXPECT_DOUBLE_EQ(views[0].reliability, 1.0 / 3.0);
  EXPECT_EQ(views[1].estimated_age, 3);
  EXPECT_DOUBLE_EQ(views[1].reliability, 1.0 / 2.0);
  out.clear();
  gw.handle_timer(24 * ms, out);
  EXPECT_EQ(polled(out, 3), 2);
}

// pMEF with nMSE at equal ages prefers the hard loop, even as loop 2; WiFresh takes loop 1.
TEST(PollingGateway, PmefPrefersTheHardLoopAtEqualAges) {
  const ErrorModel easy = scalar_model(1.0);
  const ErrorModel hard = scalar_model(1.2);
  PollingGateway pmef_gw(PollingGatewayConfig{ranked(pmef())}, 2, 10 * ms, {&easy, &hard});
  PollingGateway wifresh_gw(PollingGatewayConfig{ranked(wifresh())}, 2, 10 * ms, {&easy, &hard});
  MacActions out;
  pmef_gw.start(20 * ms, out);
  EXPECT_EQ(polled(out, 0), 2);
  out.clear();
  wifresh_gw.start(20 * ms, out);
  EXPECT_EQ(polled(out, 0), 1);
}

// Only data frames addressed to the GW count: one to a node, or a poll heard back, changes
// nothing and sends no poll.
TEST(PollingGateway, IgnoresFramesThatAreNotDataForIt) {
  PollingGateway gw(PollingGatewayConfig{ranked(wifresh())}, 2, 10 * ms);
  MacActions out;
  gw.start(0, out);
  out.clear();
  Frame elsewhere = data_frame(1, 0);
  elsewhere.header.destination = node_address(2);
  gw.handle_frame(2 * ms, elsewhere, out);
  gw.handle_frame(2 * ms, Frame{MacHeader{0, gateway_address, node_address(1)}, Poll{1}}, out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(gw.age_tracker().freshest_generation_step(1), std::nullopt);
  EXPECT_EQ(gw.stats().polls_sent, 1u);
  // Not one of loops 1..2, from a stranger, or one node speaking for the polled loop: a forged
  // step 10^6 would freeze the loop's Δ̃ for good, and an answer would trigger a poll.
  gw.handle_frame(3 * ms, data_frame(7, 0), out);
  Frame stranger = data_frame(1, 1'000'000);
  stranger.header.source = 0x0100;
  gw.handle_frame(3 * ms, stranger, out);
  Frame other_node = data_frame(1, 1'000'000);
  other_node.header.source = node_address(2);
  gw.handle_frame(3 * ms, other_node, out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(gw.stats().frames_ignored, 2u);
  EXPECT_EQ(gw.stats().frames_rejected, 3u);
  EXPECT_EQ(gw.age_tracker().freshest_generation_step(1), std::nullopt);
  EXPECT_EQ(gw.stats().polls_sent, 1u);
}

// Every data frame of a loop 1..N from its node is delivered as it came, whatever the size of
// its state and whatever the bits of its entries.
TEST(PollingGateway, DeliversDataUnchanged) {
  PollingGateway gw(PollingGatewayConfig{ranked(wifresh())}, 2, 10 * ms);
  MacActions out;
  gw.start(0, out);
  const double payload_nan = std::bit_cast<double>(std::uint64_t{0x7FF4'0000'0000'0ABCu});
  const std::vector<Data> sent = {Data{1, 3, 2, {payload_nan}}, Data{2, 4, 5, {1.5, -0.0, 2.5}},
                                  Data{1, 1, 1, {-0.0}}};
  for (const Data& d : sent) {
    out.clear();
    gw.handle_frame(2 * ms, Frame{MacHeader{9, node_address(d.loop_id), gateway_address}, d}, out);
    ASSERT_EQ(out.deliver.size(), 1u);
    ASSERT_NO_FATAL_FAILURE(expect_same_update(out.deliver[0], d));
  }
}

TEST(PollingGateway, RejectsBadConfigs) {
  const ErrorModel easy = scalar_model(1.0);
  EXPECT_THROW(PollingGateway(PollingGatewayConfig{ranked(pmef())}, 2, 10 * ms),
               std::invalid_argument);
  EXPECT_THROW(PollingGateway(PollingGatewayConfig{ranked(pmef())}, 2, 10 * ms, {&easy, nullptr}),
               std::invalid_argument);
  EXPECT_THROW(PollingGateway(PollingGatewayConfig{ranked(wifresh()), 0}, 2, 10 * ms),
               std::invalid_argument);
  EXPECT_THROW(PollingGateway(PollingGatewayConfig{ranked(wifresh())}, 2, 0),
               std::invalid_argument);
  EXPECT_THROW(PollingGateway(PollingGatewayConfig{ranked(wifresh())}, 0, 10 * ms),
               std::invalid_argument);
  // Ranking by control cost needs models made with the weight M.
  const ErrorModel weighted(Matrix::Constant(1, 1, 1.0), Matrix::Constant(1, 1, 1.0),
                            Matrix::Constant(1, 1, 2.0));
  const auto by_cost = PollingGatewayConfig{ranked(pmef(RankingMetric::control_cost))};
  EXPECT_THROW(PollingGateway(by_cost, 2, 10 * ms, {&weighted, &easy}), std::invalid_argument);
  EXPECT_NO_THROW(PollingGateway(by_cost, 2, 10 * ms, {&weighted, &weighted}));
}

// GW and PollingNodes on a hand-driven channel on a 1 ms grid: a poll reaches its node 1 ms
// after it is sent, the answer reaches the GW `answer_delay` later (the paper: a round trip
// shorter than a slot); the node of `lossy_loop` never answers. Plants sample at
// 5 ms + ν·10 ms.
struct PollingNetwork {
  PollingNetwork(PollingGatewayConfig config, std::vector<const ErrorModel*> models,
                 LoopId lossy_loop, DurationNs answer_delay = 2 * ms)
      : gw(config, models.size(), 10 * ms, models),
        lossy(lossy_loop),
        answer(answer_delay),
        polls(models.size()),
        fresh(models.size()),
        freshest(models.size(), -1) {
    for (std::size_t i = 1; i <= models.size(); ++i) {
      nodes.push_back(std::make_unique<PollingNode>(static_cast<LoopId>(i)));
    }
  }

  void run(TimeNs end) {
    struct InFlight {
      TimeNs arrival;
      Frame frame;
    };
    std::vector<InFlight> air;
    MacActions out;
    auto send_gw = [&](TimeNs now) {
      for (Frame& f : out.transmit) {
        ++polls[std::get<Poll>(f.payload).loop_id - 1];
        log.push_back(f);
        air.push_back({now + ms, std::move(f)});
      }
      out.clear();
    };
    gw.start(0, out);
    send_gw(0);
    for (TimeNs t = 0; t < end; t += ms) {
      std::vector<InFlight> arriving;
      for (const InFlight& f : air) {
        if (f.arrival == t) arriving.push_back(f);
      }
      std::erase_if(air, [t](const InFlight& f) { return f.arrival == t; });
      for (const InFlight& f : arriving) {
        if (f.frame.type() == FrameType::poll) {
          for (auto& node : nodes) {
            node->handle_frame(t, f.frame, out);
            if (node->loop() == lossy) out.transmit.clear();
            for (Frame& reply : out.transmit) air.push_back({t + answer, std::move(reply)});
            out.clear();
          }
        } else {
          gw.handle_frame(t, f.frame, out);
          for (const Data& d : out.deliver) {
            if (d.generation_step > freshest[d.loop_id - 1]) {
              freshest[d.loop_id - 1] = d.generation_step;
              ++fresh[d.loop_id - 1];
            }
          }
          send_gw(t);
        }
      }
      if (t >= 5 * ms && (t - 5 * ms) % (10 * ms) == 0) {
        const Step nu = (t - 5 * ms) / (10 * ms);
        for (auto& node : nodes) {
          node->handle_update(t, Data{node->loop(), static_cast<std::uint32_t>(nu), nu, {0.0}},
                              out);
        }
      }
      if (gw.next_wakeup() && *gw.next_wakeup() <= t) {
        gw.handle_timer(t, out);
        send_gw(t);
      }
    }
  }

  PollingGateway gw;
  LoopId lossy;
  DurationNs answer;
  std::vector<std::unique_ptr<PollingNode>> nodes;
  std::vector<std::size_t> polls;  // per loop
  std::vector<std::size_t> fresh;  // per loop: deliveries newer than all before
  std::vector<Step> freshest;      // per loop: ν of the freshest delivery
  std::vector<Frame> log;          // every poll, in order
};

// The paper's 15 scalar loops (easy, mid, hard in repeating order) over 2 s on a perfect
// channel with a 3 ms round trip: about 3 polls per sampling period for 15 loops, so the GW
// must choose. pMEF gives the hard class the most fresh updates and the easy one the fewest;
// WiFresh shares them equally (paper, Fig. "fractions"). The runs are deterministic; measured
// here 146 : 223 : 294 for pMEF and 220 : 222 : 221 for WiFresh, so the margins below are wide.
// The only timeout is the first poll at 0 ms, before any plant has sampled.
TEST(PollingGateway, PmefFavoursTheHardClassWiFreshSharesEqually) {
  const ErrorModel easy = scalar_model(1.0);
  const ErrorModel mid = scalar_model(1.1);
  const ErrorModel hard = scalar_model(1.2);
  std::vector<const ErrorModel*> models;
  for (std::size_t i = 0; i < 15; ++i) {
    models.push_back(i % 3 == 0 ? &easy : i % 3 == 1 ? &mid : &hard);
  }
  for (const RankingPolicy policy : {pmef(), wifresh()}) {
    PollingNetwork net(PollingGatewayConfig{ranked(policy)}, models, no_loop);
    net.run(2000 * ms);
    EXPECT_EQ(net.gw.stats().poll_timeouts, 1u);
    std::size_t per_class[3] = {0, 0, 0};
    for (std::size_t i = 0; i < 15; ++i) per_class[i % 3] += net.fresh[i];
    EXPECT_GT(per_class[0] + per_class[1] + per_class[2], 600u);  // 3 ms per poll, 2 s
    if (policy == pmef()) {
      EXPECT_GT(per_class[1], per_class[0] * 5 / 4);
      EXPECT_GT(per_class[2], per_class[1] * 5 / 4);
    } else {
      const auto [lo, hi] = std::minmax({per_class[0], per_class[1], per_class[2]});
      EXPECT_LE(hi - lo, hi / 20);  // within 5 %
    }
  }
}

// WiFresh with loop 2's node silent: every poll to it times out and lowers r2, but its Δ̃
// grows without bound, so r2·Δ̃2 keeps winning polls (about 1 in 2 here). The answering loops
// still get a fresh update at most of their polls. Timeouts: all of loop 2's finished polls
// plus the first poll at 0 ms (before any sample).
TEST(PollingGateway, AnUnansweringLoopCostsATimeoutPerPoll) {
  PollingNetwork w(PollingGatewayConfig{ranked(wifresh())}, {nullptr, nullptr, nullptr}, 2);
  w.run(2000 * ms);
  EXPECT_EQ(w.fresh[1], 0u);
  EXPECT_EQ(w.gw.stats().poll_timeouts, w.polls[1] + 1 - (w.gw.polled_loop() == 2 ? 1u : 0u));
  EXPECT_LT(w.gw.channel_reliability().reliability(2, 2000 * ms), 0.1);
  EXPECT_GT(w.fresh[0], 80u);
  EXPECT_GT(w.fresh[2], 80u);
}

// The GW's ranking against the reference, select(gateway_loop_views(...)) on a tracker and a
// ChannelReliability fed the same events, over long pseudo-random runs: every poll goes to the
// loop the reference picks and loop_views() equals the reference views, for every policy.
// The loops share models (equal scores, so ties to the lowest id), one is noiseless (score
// −infinity whatever its age) and one is 2×2; data comes from polled and unpolled loops, as
// repeats, older updates and late answers, polls time out, and windows and periods are short
// enough that Δ̃ ticks and events leave the window between polls, also exactly at a poll.
// With 1, 6 or 9 loops the gateway scans; with 160 it asks its GroupedRankingIndex.
TEST(PollingGateway, EveryPollGoesToTheReferenceArgmax) {
  const ErrorModel easy = scalar_model(1.0);
  const ErrorModel hard = scalar_model(1.2);
  const ErrorModel stable = scalar_model(0.5);
  const ErrorModel noiseless(Matrix::Constant(1, 1, 1.1), Matrix::Zero(1, 1));
  Matrix a2(2, 2);
  a2 << 1.1, 0.2, 0.0, 0.9;
  const ErrorModel planar(a2, Matrix::Identity(2, 2));
  const std::vector<const ErrorModel*> kinds = {&easy, &hard, &stable, &noiseless, &planar};
  // Both scans; 1, 6 and 9 loops pad the AVX2 scan's last four lanes with 3, 2 and 3.
  struct Case {
    bool avx2;
    std::size_t loops;
  };
  std::vector<Case> cases;
  for (const bool avx2 : {true, false}) {
    for (const std::size_t loops : {1, 6, 9, 160}) cases.push_back({avx2, loops});
  }
  for (const auto [avx2, loops] : cases) {
    std::vector<const ErrorModel*> models;
    for (std::size_t i = 0; i < loops; ++i) models.push_back(kinds[i % kinds.size()]);

    const RankingPolicy policies[] = {wifresh(),
                                      pmef(),
                                      pmef(RankingMetric::mse),
                                      mef(),
                                      mef(RankingMetric::mse),
                                      RankingPolicy{RankingMetric::age, false}};
    struct Timing {
      DurationNs window;
      DurationNs period;
      DurationNs timeout;
    };
    const Timing timings[] = {
        {500 * ms, 10 * ms, 8 * ms}, {20 * ms, 7 * ms, 3 * ms}, {3 * ms, 1 * ms, 1 * ms}};
    std::uint64_t seed = 1;
    for (const RankingPolicy& policy : policies) {
      for (const Timing& timing : timings) {
        SCOPED_TRACE(testing::Message() << loops << " loops " << name(policy.metric)
                                        << (policy.channel_aware ? " r" : "") << " window "
                                        << timing.window << " period " << timing.period
                                        << (avx2 ? " avx2" : " scalar"));
        PollingGatewayConfig config{ranked(policy), timing.timeout, timing.window};
        config.avx2_scan = avx2;
        PollingGateway gw(config, loops, timing.period, models);
        ASSERT_EQ(gw.avx2_scan(), avx2 && cpu_has_avx2());
        GatewayAgeTracker ages(loops, timing.period);
        ChannelReliability reliability(loops, timing.window);
        std::mt19937_64 rng(seed++);
        std::vector<Step> newest(loops, 0);
        LoopId polled_loop = no_loop;
        TimeNs deadline = 0;
        std::uint64_t polls = 0;
        MacActions out;
        // The reference's choice at `now`, sent as the GW sends its poll.
        const auto expect_poll = [&](TimeNs now) {
          const LoopId expected =
              select(gateway_loop_views(now, ages, reliability, models), policy);
          reliability.on_poll_sent(now, expected);
          polled_loop = expected;
          deadline = now + timing.timeout;
          ASSERT_EQ(out.transmit.size(), 1u);
          ASSERT_EQ(std::get<Poll>(out.transmit[0].payload).loop_id, expected) << "poll " << polls;
          ASSERT_EQ(gw.polled_loop(), expected);
          ++polls;
        };
        TimeNs now = static_cast<TimeNs>(rng() % 8) * (ms / 4);
        gw.start(now, out);
        expect_poll(now);
        for (int k = 0; k < 4000 && !testing::Test::HasFatalFailure(); ++k) {
          out.clear();
          now += static_cast<TimeNs>(rng() % 9) * (ms / 4);
          const std::uint64_t action = rng() % 8;
          if (action < 4) {
            // Data: from the polled loop (an answer), or from any loop, loop N + 1 included.
            const LoopId loop =
                action < 3 ? polled_loop : static_cast<LoopId>(1 + rng() % (loops + 1));
            Step nu = rng() % 4 == 0 ? 0 : 1;
            if (loop <= loops) {
              nu = action == 3 && rng() % 2 == 0 ? newest[loop - 1] - 1 : newest[loop - 1] + nu;
              newest[loop - 1] = std::max(newest[loop - 1], nu);
            }
            gw.handle_frame(now, data_frame(loop, nu), out);
            ASSERT_EQ(out.deliver.size(), loop <= loops ? 1u : 0u);  // loop N + 1: rejected
            if (loop <= loops) ages.on_data(now, loop, nu);
            if (loop == polled_loop) {
              reliability.on_data_received(now, loop);
              expect_poll(now);
            } else {
              ASSERT_TRUE(out.transmit.empty());
            }
          } else if (action < 6) {
            gw.handle_timer(now, out);
            if (now >= deadline) {
              expect_poll(now);
            } else {
              ASSERT_TRUE(out.empty());
            }
          }
          // The views the GW would rank now, as the reference has them.
          const std::vector<LoopView> views = gw.loop_views(now);
          const std::vector<LoopView> reference =
              gateway_loop_views(now, ages, reliability, models);
          ASSERT_EQ(views.size(), reference.size());
          for (std::size_t i = 0; i < views.size(); ++i) {
            ASSERT_EQ(views[i].estimated_age, reference[i].estimated_age) << "loop " << i + 1;
            ASSERT_EQ(views[i].reliability, reference[i].reliability) << "loop " << i + 1;
          }
        }
        EXPECT_GT(polls, 1000u);
        EXPECT_EQ(gw.stats().polls_sent, polls);
        if (loops >= PollingGateway::grouped_min_loops) {
          EXPECT_GT(gw.grouped_selections(), polls / 2);
        } else {
          EXPECT_EQ(gw.grouped_selections(), 0u);
        }
      }
    }
  }
}

// Without error models (WiFresh needs none) the ranking is the same.
TEST(PollingGateway, WiFreshWithoutModelsMatchesTheReference) {
  PollingGateway gw(PollingGatewayConfig{ranked(wifresh()), 2 * ms, 15 * ms}, 4, 3 * ms);
  GatewayAgeTracker ages(4, 3 * ms);
  ChannelReliability reliability(4, 15 * ms);
  MacActions out;
  std::mt19937_64 rng(99);
  TimeNs now = 0;
  gw.start(now, out);
  for (int k = 0; k < 2000; ++k) {
    const LoopId expected = select(gateway_loop_views(now, ages, reliability, {}), wifresh());
    ASSERT_EQ(out.transmit.size(), 1u);
    ASSERT_EQ(std::get<Poll>(out.transmit[0].payload).loop_id, expected) << "poll " << k;
    reliability.on_poll_sent(now, expected);
    out.clear();
    now += static_cast<TimeNs>(1 + rng() % 8) * (ms / 4);
    if (rng() % 3 != 0) {
      gw.handle_frame(now, data_frame(expected, k), out);
      ages.on_data(now, expected, k);
      reliability.on_data_received(now, expected);
    } else {
      now = std::max(now, gw.next_wakeup().value());
      gw.handle_timer(now, out);
    }
  }
}

// Ages beyond the GW's memo tables (65536 periods) rank as the views do: T_s = 1 ns, so Δ̃
// reaches 10^5 and more.
TEST(PollingGateway, HugeAgesMatchTheReference) {
  const ErrorModel easy = scalar_model(1.0);
  const ErrorModel hard = scalar_model(1.2);
  const std::vector<const ErrorModel*> models = {&easy, &hard, &easy};
  for (const bool avx2 : {true, false}) {
    for (const RankingPolicy policy : {wifresh(), pmef()}) {
      PollingGatewayConfig config{ranked(policy), 30'000, 50'000};
      config.avx2_scan = avx2;
      PollingGateway gw(config, 3, 1, models);
      MacActions out;
      TimeNs now = 100'000;
      for (int k = 0; k < 12; ++k) {
        const LoopId expected = select(gw.loop_views(now), policy);
        out.clear();
        if (k == 0) {
          gw.start(now, out);
        } else {
          gw.handle_timer(now, out);
        }
        ASSERT_EQ(out.transmit.size(), 1u);
        EXPECT_EQ(std::get<Poll>(out.transmit[0].payload).loop_id, expected) << "poll " << k;
        now += 30'000 + 7'919 * k;  // past the deadline, by a little more each time
      }
    }
  }
}

// Ages that grow one tick per poll through the ends of the log-f tables (64 entries, then
// doubling up to 65536, past which log f is computed at each use): no node ever answers, a
// poll times out every 8 ms and Δ̃ ticks every 10 to 14 ms (a period per loop, so the loops'
// ages differ and tick at different polls), so every loop ticks once or not between two
// polls, up to Δ̃ = 70,000. Each poll against select() over the gateway's views, on both
// scans (the AVX2 lanes leave a tick past a table's end to the scalar code; a scan that kept
// the last log f there fails here).
TEST(PollingGateway, AgesTickingPastTheTablesMatchTheReference) {
  const ErrorModel easy = scalar_model(1.0);
  const std::vector<const ErrorModel*> models(5, &easy);
  for (const bool avx2 : {true, false}) {
    for (const RankingPolicy policy : {wifresh(), pmef(RankingMetric::mse)}) {
      SCOPED_TRACE(testing::Message() << name(policy.metric) << (avx2 ? " avx2" : " scalar"));
      PollingGatewayConfig config{ranked(policy), 8 * ms, 500 * ms};
      config.avx2_scan = avx2;
      config.loop_sample_periods = {10 * ms, 11 * ms, 12 * ms, 13 * ms, 14 * ms};
      PollingGateway gw(config, models.size(), 10 * ms, models);
      MacActions out;
      gw.start(0, out);
      std::uint64_t polls = 1;
      for (TimeNs now = 8 * ms; now < 70'000 * 10 * ms; now += 8 * ms) {
        const LoopId expected = select(gw.loop_views(now), policy);
        out.clear();
        gw.handle_timer(now, out);
        ASSERT_EQ(out.transmit.size(), 1u);
        ASSERT_EQ(std::get<Poll>(out.transmit[0].payload).loop_id, expected) << "poll " << polls;
        ++polls;
      }
      EXPECT_GT(gw.loop_views(70'000 * 10 * ms).front().estimated_age, 65'536);
    }
  }
}

TEST(PollingGateway, RunsAreDeterministic) {
  const ErrorModel easy = scalar_model(1.0);
  const ErrorModel hard = scalar_model(1.2);
  PollingNetwork a(PollingGatewayConfig{ranked(pmef())}, {&easy, &hard, &hard}, 3);
  PollingNetwork b(PollingGatewayConfig{ranked(pmef())}, {&easy, &hard, &hard}, 3);
  a.run(1000 * ms);
  b.run(1000 * ms);
  EXPECT_EQ(a.log, b.log);
  EXPECT_FALSE(a.log.empty());
}

// The first polls of two logs, as many as the shorter has: a silent node changes how many
// polls fit in a run (timeouts are longer than answers) even for a GW polling in fixed order.
bool same_first_polls(const std::vector<Frame>& a, const std::vector<Frame>& b) {
  const std::size_t n = std::min(a.size(), b.size());
  return std::equal(a.begin(), a.begin() + static_cast<std::ptrdiff_t>(n), b.begin());
}

// The counterpart of RunsAreDeterministic: each input the GW ranks by changes the order of its
// polls, so a GW that polled in a fixed order, whatever its channel history (which node stays
// silent), error models (eq. pmef ranks by nMSE(Δ̃)) or policy, fails here.
TEST(PollingGateway, RunsDifferWhenAnInputDiffers) {
  const ErrorModel easy = scalar_model(1.0);
  const ErrorModel hard = scalar_model(1.2);
  PollingNetwork reference(PollingGatewayConfig{ranked(pmef())}, {&easy, &hard, &hard}, 3);
  PollingNetwork all_answer(PollingGatewayConfig{ranked(pmef())}, {&easy, &hard, &hard}, no_loop);
  PollingNetwork swapped_models(PollingGatewayConfig{ranked(pmef())}, {&hard, &easy, &hard}, 3);
  PollingNetwork other_policy(PollingGatewayConfig{ranked(wifresh())}, {&easy, &hard, &hard}, 3);
  for (PollingNetwork* net : {&reference, &all_answer, &swapped_models, &other_policy}) {
    net->run(1000 * ms);
    EXPECT_GT(net->log.size(), 100u);
  }
  EXPECT_FALSE(same_first_polls(reference.log, all_answer.log));
  EXPECT_FALSE(same_first_polls(reference.log, swapped_models.log));
  EXPECT_FALSE(same_first_polls(reference.log, other_policy.log));
}

// `inner` without its ranking() capability: the gateway must then ask select() at every poll
// (counted), over loop_views(now).
class PlainOnly final : public SchedulingPolicy {
 public:
  explicit PlainOnly(std::shared_ptr<SchedulingPolicy> inner) : inner_(std::move(inner)) {}
  std::string_view name() const override { return inner_->name(); }
  bool needs_error_models() const override { return inner_->needs_error_models(); }
  LoopId select(TimeNs now, std::uint64_t grant, std::span<const LoopView> loops) override {
    ++selects;
    return inner_->select(now, grant, loops);
  }
  std::uint64_t selects = 0;

 private:
  std::shared_ptr<SchedulingPolicy> inner_;
};

// The cached scorer against the policy's own plain select(): two gateways, one with the
// ranking policy (cached, select_cached) and one with the same policy behind PlainOnly (plain
// select over the views), fed the same seeded pseudo-random events (answers, unpolled and old
// data, timeouts, short windows and periods so Δ̃ ticks and events leave the window between
// polls), send the same poll at every poll, for every ranking policy of the registry and
// metric.
TEST(PollingGateway, CachedSelectionEqualsThePlainSelectOfTheSamePolicy) {
  // Models with a control-cost weight (unequal, so the control cost ranks unlike the MSE).
  const auto weighted = [](double a, double sigma, double weight) {
    return ErrorModel(Matrix::Constant(1, 1, a), Matrix::Constant(1, 1, sigma),
                      Matrix::Constant(1, 1, weight));
  };
  const ErrorModel easy = weighted(1.0, 1.0, 30.0);
  const ErrorModel hard = weighted(1.2, 1.0, 2.0);
  const ErrorModel noiseless = weighted(1.1, 0.0, 1.0);
  constexpr std::size_t loops = 7;
  const std::vector<const ErrorModel*> models = {&easy, &hard, &noiseless, &hard,
                                                 &easy, &hard, &easy};
  std::uint64_t seed = 11;
  for (const PolicyInfo& info : registered_policies()) {
    for (const RankingMetric metric : {RankingMetric::nmse, RankingMetric::mse, RankingMetric::age,
                                       RankingMetric::control_cost}) {
      const std::shared_ptr<SchedulingPolicy> policy = info.make(metric);
      if (!policy->ranking()) continue;  // not of the ranking family: no cached scorer
      SCOPED_TRACE(testing::Message() << info.name << " " << name(metric));
      const auto plain = std::make_shared<PlainOnly>(info.make(metric));
      // The scalar scan for every other policy and metric.
      PollingGatewayConfig cached_config{policy, 2 * ms, 20 * ms};
      cached_config.avx2_scan = seed % 2 == 0;
      PollingGateway cached_gw(cached_config, loops, 3 * ms, models);
      PollingGateway plain_gw(PollingGatewayConfig{plain, 2 * ms, 20 * ms}, loops, 3 * ms, models);
      std::mt19937_64 rng(seed++);
      std::vector<Step> newest(loops, 0);
      MacActions cached_out;
      MacActions plain_out;
      const auto same_actions = [&](const char* event) {
        ASSERT_EQ(cached_out.transmit.size(), plain_out.transmit.size()) << event;
        if (!cached_out.transmit.empty()) {
          ASSERT_EQ(std::get<Poll>(cached_out.transmit[0].payload).loop_id,
                    std::get<Poll>(plain_out.transmit[0].payload).loop_id)
              << event << ", poll " << cached_gw.stats().polls_sent;
        }
        cached_out.clear();
        plain_out.clear();
      };
      TimeNs now = 0;
      cached_gw.start(now, cached_out);
      plain_gw.start(now, plain_out);
      same_actions("start");
      for (int k = 0; k < 3000 && !testing::Test::HasFatalFailure(); ++k) {
        now += static_cast<TimeNs>(rng() % 9) * (ms / 4);
        if (rng() % 3 == 0) {
          cached_gw.handle_timer(now, cached_out);
          plain_gw.handle_timer(now, plain_out);
          same_actions("timer");
          continue;
        }
        const LoopId loop =
            rng() % 2 == 0 ? cached_gw.polled_loop() : static_cast<LoopId>(1 + rng() % loops);
        const Step nu = rng() % 4 == 0 ? newest[loop - 1] - 1 : newest[loop - 1] + 1;
        newest[loop - 1] = std::max(newest[loop - 1], nu);
        cached_gw.handle_frame(now, data_frame(loop, nu), cached_out);
        plain_gw.handle_frame(now, data_frame(loop, nu), plain_out);
        same_actions("data");
      }
      EXPECT_GT(cached_gw.stats().polls_sent, 1000u);
      EXPECT_EQ(plain_gw.stats().polls_sent, cached_gw.stats().polls_sent);
      EXPECT_EQ(plain->selects, plain_gw.stats().polls_sent);
    }
  }
}

// A policy outside the ranking family on the polling mechanism: round robin polls 1, 2, ..., N,
// 1, ... by the poll count, answered or timed out.
TEST(PollingGateway, TakesAnyPolicyRoundRobinPollsInIdOrder) {
  PollingGateway gw(PollingGatewayConfig{std::make_shared<RoundRobinPolicy>(), 8 * ms}, 3, 10 * ms);
  MacActions out;
  gw.start(0, out);
  std::vector<LoopId> polls{polled(out, 0)};
  TimeNs now = 0;
  for (std::uint16_t k = 1; k < 7; ++k) {
    out.clear();
    if (k % 2 == 0) {
      now += ms;
      gw.handle_frame(now, data_frame(gw.polled_loop(), k), out);
    } else {
      now = gw.next_wakeup().value();
      gw.handle_timer(now, out);
    }
    polls.push_back(polled(out, k));
  }
  EXPECT_EQ(polls, (std::vector<LoopId>{1, 2, 3, 1, 2, 3, 1}));
}

// What the policy hears: every poll sent, answered or timed out, and every delivered update of
// loops 1..N, in order.
TEST(PollingGateway, FeedsThePolicyItsFeedback) {
  class Recording final : public SchedulingPolicy {
   public:
    std::string_view name() const override { return "recording"; }
    LoopId select(TimeNs, std::uint64_t grant, std::span<const LoopView> loops) override {
      return loops[grant % loops.size()].loop;
    }
    void on_poll_sent(TimeNs now, LoopId loop) override { record("sent", now, loop); }
    void on_poll_answered(TimeNs now, LoopId loop) override { record("answered", now, loop); }
    void on_poll_timed_out(TimeNs now, LoopId loop) override { record("timeout", now, loop); }
    void on_update_delivered(TimeNs now, LoopId loop) override { record("delivered", now, loop); }
    std::vector<std::string> events;

   private:
    void record(const char* what, TimeNs now, LoopId loop) {
      events.push_back(std::string(what) + " " + std::to_string(now / ms) + " " +
                       std::to_string(loop));
    }
  };
  const auto policy = std::make_shared<Recording>();
  PollingGateway gw(PollingGatewayConfig{policy, 8 * ms}, 2, 10 * ms);
  MacActions out;
  gw.start(0, out);                                // poll 1
  gw.handle_frame(2 * ms, data_frame(2, 0), out);  // unpolled data
  gw.handle_frame(3 * ms, data_frame(1, 0), out);  // the answer: poll 2
  gw.handle_frame(4 * ms, data_frame(3, 0), out);  // not a loop of this network
  gw.handle_timer(11 * ms, out);                   // poll 2 times out: poll 1
  EXPECT_EQ(policy->events,
            (std::vector<std::string>{"sent 0 1", "delivered 2 2", "delivered 3 1", "answered 3 1",
                                      "sent 3 2", "timeout 11 2", "sent 11 1"}));
}

// The counters of the exchange in PollsTheNextLoopAsSoonAsTheAnswerArrives: two round trips
// of 3 ms (10 → 13, 13 → 16), then a timeout.
TEST(PollingGateway, CountsPollsRoundTripsAndTimeouts) {
  PollingGateway gw(PollingGatewayConfig{ranked(wifresh())}, 2, 10 * ms);
  MacActions out;
  gw.start(10 * ms, out);
  gw.handle_frame(13 * ms, data_frame(1, 0), out);
  gw.handle_frame(16 * ms, data_frame(2, 1), out);
  gw.handle_timer(24 * ms, out);
  MacStats expected;
  expected.polls_sent = 4;
  expected.poll_timeouts = 1;
  expected.poll_round_trips = 2;
  expected.poll_round_trip_total_ns = 6 * ms;
  expected.poll_round_trip_max_ns = 3 * ms;
  expected.frames_received = 2;
  EXPECT_EQ(gw.stats(), expected);
  EXPECT_DOUBLE_EQ(gw.stats().mean_poll_round_trip_ns(), 3e6);
}

// An answer after its poll's timeout, N = 2, WiFresh, poll timeout 8 ms:
//   time (ms)  10      18               19                 20                   21
//   GW         P(1)    timeout → P(2)   rx 1: late,        rx 2: round trip     rx 1 again:
//                                       no poll            2 ms → P(2)          not late twice,
//                                                          (r2·Δ̃2 = 1 >         no poll
//                                                          r1·Δ̃1 = 1/2)
//   wakeups    18      26               26                 28                   28
TEST(PollingGateway, CountsAnAnswerAfterItsTimeoutAsLateNotAsARoundTrip) {
  PollingGateway gw(PollingGatewayConfig{ranked(wifresh())}, 2, 10 * ms);
  MacActions out;
  gw.start(10 * ms, out);
  out.clear();
  gw.handle_timer(18 * ms, out);
  EXPECT_EQ(polled(out, 1), 2);

  out.clear();
  gw.handle_frame(19 * ms, data_frame(1, 0), out);
  EXPECT_EQ(out.deliver.size(), 1u);
  EXPECT_TRUE(out.transmit.empty());  // the timeout already polled the next loop
  EXPECT_EQ(gw.stats().late_poll_answers, 1u);
  EXPECT_EQ(gw.stats().poll_round_trips, 0u);
  EXPECT_EQ(gw.next_wakeup(), 26 * ms);

  out.clear();
  gw.handle_frame(20 * ms, data_frame(2, 1), out);
  EXPECT_EQ(polled(out, 2), 2);
  EXPECT_EQ(gw.stats().poll_round_trips, 1u);
  EXPECT_EQ(gw.stats().poll_round_trip_max_ns, 2 * ms);

  out.clear();
  gw.handle_frame(21 * ms, data_frame(1, 1), out);
  EXPECT_EQ(out.deliver.size(), 1u);
  EXPECT_TRUE(out.transmit.empty());
  EXPECT_EQ(gw.stats().late_poll_answers, 1u);
  EXPECT_EQ(gw.stats().poll_round_trips, 1u);
  EXPECT_EQ(gw.stats().polls_sent, 3u);
  EXPECT_EQ(gw.stats().poll_timeouts, 1u);
  EXPECT_EQ(gw.next_wakeup(), 28 * ms);
}

// Data frames of loop ids outside 1..N, or whose source is another node, are rejected: not
// delivered, no answer to the outstanding poll. Frames not for the GW are ignored.
TEST(PollingGateway, RejectsDataFromUnknownSources) {
  PollingGateway gw(PollingGatewayConfig{ranked(wifresh())}, 2, 10 * ms);
  MacActions out;
  gw.start(10 * ms, out);
  EXPECT_EQ(polled(out, 0), 1);
  out.clear();
  gw.handle_frame(11 * ms, data_frame(no_loop, 0), out);
  gw.handle_frame(11 * ms, data_frame(3, 0), out);  // N = 2
  Frame from_node_2 = data_frame(1, 0);
  from_node_2.header.source = node_address(2);
  gw.handle_frame(11 * ms, from_node_2, out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(gw.age_tracker().freshest_generation_step(1), std::nullopt);
  gw.handle_frame(11 * ms, Frame{MacHeader{0, gateway_address, node_address(1)}, Poll{1}}, out);
  Frame to_node_2 = data_frame(1, 0);
  to_node_2.header.destination = node_address(2);
  gw.handle_frame(11 * ms, to_node_2, out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(gw.stats().frames_received, 5u);
  EXPECT_EQ(gw.stats().frames_rejected, 3u);
  EXPECT_EQ(gw.stats().frames_ignored, 2u);

  gw.handle_frame(12 * ms, data_frame(1, 0), out);  // the answer
  EXPECT_EQ(out.deliver.size(), 1u);
  EXPECT_EQ(polled(out, 1), 2);
  EXPECT_EQ(gw.stats().poll_round_trips, 1u);
  EXPECT_EQ(gw.stats().poll_round_trip_total_ns, 2 * ms);
}

// MEF by age with loop 1 at T_1 = 10 ms and loop 2 at T_2 = 20 ms, poll timeout 12 ms: each
// Δ̃ counts its loop's own periods. Counted in 10 ms for both (the network's T_s), loop 2 would
// be polled at 41 ms.
//   time (ms)   0        5             17          29          41          53
//   GW          P(1)     rx 1 → P(1)   timeout     timeout     timeout     timeout
//   Δ̃ 1, 2      1  1     1  1          2  1        3  2        4  3        5  3
//   polled      1        1 (tie)       1           1           1           1
//   (T_s only)  1        1             1 (2 2)     1 (3 3)     2 (4 5)     2 (5 6)
TEST(PollingGateway, RanksEachLoopByTheAgeInItsOwnPeriods) {
  const auto run = [](std::vector<DurationNs> periods) {
    PollingGatewayConfig config{ranked(mef(RankingMetric::age)), 12 * ms};
    config.loop_sample_periods = std::move(periods);
    PollingGateway gw(config, 2, 10 * ms);
    std::vector<LoopId> polls;
    std::vector<std::pair<Step, Step>> ages;
    MacActions out;
    const auto note = [&](TimeNs now) {
      polls.push_back(std::get<Poll>(out.transmit.at(0).payload).loop_id);
      const std::vector<LoopView> views = gw.loop_views(now);
      ages.emplace_back(views[0].estimated_age, views[1].estimated_age);
      out.clear();
    };
    gw.start(0, out);
    note(0);
    gw.handle_frame(5 * ms, data_frame(1, 0), out);
    out.deliver.clear();
    note(5 * ms);
    for (const TimeNs at : {17 * ms, 29 * ms, 41 * ms, 53 * ms}) {
      EXPECT_EQ(gw.next_wakeup(), at);
      gw.handle_timer(at, out);
      note(at);
    }
    return std::make_pair(polls, ages);
  };
  const auto [own, own_ages] = run({10 * ms, 20 * ms});
  EXPECT_EQ(own, (std::vector<LoopId>{1, 1, 1, 1, 1, 1}));
  EXPECT_EQ(own_ages,
            (std::vector<std::pair<Step, Step>>{{1, 1}, {1, 1}, {2, 1}, {3, 2}, {4, 3}, {5, 3}}));
  const auto [network, network_ages] = run({});
  EXPECT_EQ(network, (std::vector<LoopId>{1, 1, 1, 1, 2, 2}));
  EXPECT_EQ(network_ages[4], (std::pair<Step, Step>{4, 5}));
}

TEST(PollingGateway, RefusesPeriodsThatDoNotMatchTheLoops) {
  PollingGatewayConfig config{ranked(wifresh())};
  config.loop_sample_periods = {10 * ms};
  EXPECT_THROW(PollingGateway(config, 2, 10 * ms), std::invalid_argument);
  config.loop_sample_periods = {10 * ms, 0};
  EXPECT_THROW(PollingGateway(config, 2, 10 * ms), std::invalid_argument);
}

}  // namespace
}  // namespace ncsmac::mac
