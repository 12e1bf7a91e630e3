// A RunResult survives bytes bit for bit: a simulated one with its trace, and a hand-filled
// one whose every field differs (NaN with a payload, -0.0, infinity, a divergence text), so a
// field the codec forgot would come back as its default and fail.
#include "ncsmac/experiment/run_result_codec.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include "ncsmac/sim/simulator.hpp"
#include "sim/sim_test_support.hpp"

namespace ncsmac::experiment {
namespace {

// Doubles compared by their bits: NaN equals itself and -0.0 differs from 0.0.
std::uint64_t bits(double value) { return std::bit_cast<std::uint64_t>(value); }

KpiMeans means_from(double base) {
  return KpiMeans{base + 0.1, base + 0.2, base + 0.3, base + 0.4, base + 0.5, static_cast<Step>(base) + 6};
}

sim::RunResult hand_filled() {
  sim::RunResult r;
  r.repetition = 7;
  for (int i = 0; i < 2; ++i) {
    sim::LoopResult loop;
    static_cast<KpiMeans&>(loop) = means_from(10.0 * (i + 1));
    loop.class_name = i == 0 ? "easy" : "";
    loop.transmissions = 101 + i;
    loop.deliveries = 102 + i;
    loop.collisions = 103 + i;
    loop.link_losses = 104 + i;
    loop.half_duplex_losses = 105 + i;
    loop.delivery_share = i == 0 ? -0.0 : 0.25;
    r.loops.push_back(loop);
  }
  r.network = means_from(40);
  r.network.mean_lqg_cost = std::numeric_limits<double>::infinity();
  r.transmissions = 201;
  r.deliveries = 202;
  r.collisions = 203;
  r.poll_round_trips = 204;
  r.mean_poll_round_trip_ms = std::bit_cast<double>(std::uint64_t{0x7ff8000000000abcULL});  // NaN, payload
  r.max_poll_round_trip_ms = 3.5;
  r.poll_timeouts = 205;
  r.late_poll_answers = 206;
  r.diverged = true;
  r.divergence = "loop 2 at step 17: |x|² = 1e12";
  r.steps_simulated = 18;
  r.trace.push_back({2, 16, 3, {1.0, -2.0}, {0.5, -1.5}, {0.25}});
  r.trace.push_back({2, 17, 4, {}, {}, {}});
  return r;
}

TEST(RunResultCodec, EveryFieldOfAHandFilledResultComesBackBitForBit) {
  const sim::RunResult original = hand_filled();
  const std::string bytes = encode_run_result(original);
  const sim::RunResult back = decode_run_result(bytes);
  // Where == cannot tell: the NaN's payload and the signed zero.
  EXPECT_EQ(bits(back.mean_poll_round_trip_ms), bits(original.mean_poll_round_trip_ms));
  ASSERT_EQ(back.loops.size(), 2u);
  EXPECT_EQ(bits(back.loops[0].delivery_share), bits(-0.0));
  // Every field, the NaN aside (it equals nothing).
  sim::RunResult expected = original;
  sim::RunResult got = back;
  expected.mean_poll_round_trip_ms = got.mean_poll_round_trip_ms = 0;
  sim::testing::expect_identical(got, expected);
  EXPECT_EQ(encode_run_result(back), bytes);
}

TEST(RunResultCodec, ASimulatedRunWithItsTraceComesBackIdentical) {
  sim::SimulationConfig config = sim::testing::make_config(4, sim::testing::spec_of("pmef"), "lab", {"easy", "hard"});
  config.step_count = 200;
  config.window = EvaluationWindow{11, 199};
  config.traced_loops = {1, 3};
  const sim::RunResult run = sim::simulate(config, 2);
  ASSERT_FALSE(run.trace.empty());
  sim::testing::expect_identical(decode_run_result(encode_run_result(run)), run);
}

TEST(RunResultCodec, DamagedBytesAreRefusedWithAReason) {
  const std::string bytes = encode_run_result(hand_filled());
  EXPECT_THAT([&] { decode_run_result(bytes.substr(0, bytes.size() - 1)); },
              ::testing::ThrowsMessage<std::runtime_error>(::testing::HasSubstr("cut short")));
  EXPECT_THAT([&] { decode_run_result(bytes + "x"); },
              ::testing::ThrowsMessage<std::runtime_error>(::testing::HasSubstr("bytes left over")));
  std::string other_order = bytes;
  std::swap(other_order[0], other_order[7]);
  EXPECT_THAT([&] { decode_run_result(other_order); },
              ::testing::ThrowsMessage<std::runtime_error>(::testing::HasSubstr("same byte order")));
  // A loop count far beyond what the bytes hold (the count after the marker and repetition).
  std::string huge = bytes;
  huge[16 + 7] = '\x7f';
  EXPECT_THAT([&] { decode_run_result(huge); },
              ::testing::ThrowsMessage<std::runtime_error>(::testing::HasSubstr("count exceeds")));
}

}  // namespace
}  // namespace ncsmac::experiment
