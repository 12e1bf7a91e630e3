// Tests for src/sim/loop_replay.cpp: the replay of a delivery log over arrays equals
// ScalarLoopBatch (the event engine's loops) stepped with the same updates, bit for bit, the AoI
// sums and the first divergence in sampling order included; replay_history_steps refuses what
// cannot be replayed.
#include "ncsmac/sim/loop_replay.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <memory>
#include <vector>

#include "ncsmac/control/scalar_loop_batch.hpp"
#include "ncsmac/sim/simulator.hpp"
#include "sim_test_support.hpp"

namespace ncsmac::sim {
namespace {

using testing::make_config;
using testing::spec_of;

std::uint64_t bits(double value) { return std::bit_cast<std::uint64_t>(value); }

TEST(LoopReplay, HistoryIsTheLongestGapAndRefusesWhatCannotBeReplayed) {
  EXPECT_EQ(replay_history_steps({}, 3), 1);
  const std::vector<ControllerDelivery> ok = {{5, 0, 4}, {9, 2, 1}, {9, 1, 7}};
  EXPECT_EQ(replay_history_steps(ok, 3), 8);
  const std::vector<ControllerDelivery> own_step = {{5, 0, 5}};
  EXPECT_EQ(replay_history_steps(own_step, 3), 0);
  const std::vector<ControllerDelivery> no_such_loop = {{5, 3, 1}};
  EXPECT_EQ(replay_history_steps(no_such_loop, 3), 0);
}

// Three loops (easy, mid, hard), updates delivered at steps and with ages of their own, stale
// ones among them; the reference steps ScalarLoopBatch as the event engine does.
TEST(LoopReplay, EqualsScalarLoopBatchWithTheSameDeliveries) {
  SimulationConfig config = make_config(3, spec_of("round_robin"), "lab", {"easy", "mid", "hard"});
  config.seed = 11;
  config.step_count = 400;
  config.window = EvaluationWindow{40, 359};
  constexpr std::uint64_t kRepetition = 2;
  std::vector<ControllerDelivery> deliveries;
  for (Step t = 1; t < config.step_count; ++t) {
    for (std::uint32_t k = 0; k < 3; ++k) {
      if (t % (k + 3) != 0) continue;
      deliveries.push_back({t, k, t - 1 - (t % (k + 2))});  // ν < t, some older than the held one
    }
  }
  ScalarLoopBatch batch;
  std::vector<std::shared_ptr<const ErrorModel>> models;
  std::vector<const ErrorModel*> model_pointers;
  for (std::size_t k = 0; k < 3; ++k) {
    const LoopSetup& setup = config.loops[k];
    models.push_back(std::make_shared<const ErrorModel>(setup.system.A(), setup.system.sigma(),
                                                        setup.design.control_cost_weight));
    model_pointers.push_back(models.back().get());
    batch.add(setup.system, setup.design,
              NoiseStream(config.seed, k + 1, kRepetition), 0.0,
              config.window, models.back());
  }
  std::vector<std::vector<double>> states(3);
  auto next = deliveries.begin();
  for (Step t = 0; t < config.step_count; ++t) {
    for (; next != deliveries.end() && next->before_step == t; ++next) {
      batch.offer_update(next->loop_index, next->generated_step,
                         states[next->loop_index][static_cast<std::size_t>(next->generated_step)]);
    }
    for (std::size_t k = 0; k < 3; ++k) {
      states[k].push_back(batch.sample(k));
      batch.control(k);
    }
  }
  // The AVX2 kernel where the CPU has it, and the portable one, which every CPU runs.
  for (const ReplayKernel kernel : {ReplayKernel::best, ReplayKernel::portable}) {
    SCOPED_TRACE(kernel == ReplayKernel::best ? "best kernel" : "portable kernel");
    RunResult result;
    result.loops.resize(3);
    ASSERT_TRUE(replay_loops(config, kRepetition, deliveries, replay_history_steps(deliveries, 3),
                             model_pointers, {}, kNeverStop, result, kernel));
    EXPECT_EQ(result.steps_simulated, config.step_count);
    EXPECT_FALSE(result.diverged);
    for (std::size_t k = 0; k < 3; ++k) {
      SCOPED_TRACE("loop " + std::to_string(k + 1));
      const KpiMeans want = batch.metrics(k).means();
      const LoopResult& got = result.loops[k];
      EXPECT_EQ(bits(got.mean_aoi), bits(want.mean_aoi));
      EXPECT_EQ(bits(got.mean_mse), bits(want.mean_mse));
      EXPECT_EQ(bits(got.mean_nmse), bits(want.mean_nmse));
      EXPECT_EQ(bits(got.mean_estimation_error_sq), bits(want.mean_estimation_error_sq));
      EXPECT_EQ(bits(got.mean_lqg_cost), bits(want.mean_lqg_cost));
      EXPECT_EQ(got.max_aoi, want.max_aoi);
    }
  }
}

// 37 loops of every class (lanes padded), a delivery per loop every few steps: the portable
// kernel gives the best one's bits in every field, the first divergence included.
TEST(LoopReplay, ThePortableKernelGivesTheBestKernelsBits) {
  SimulationConfig config = make_config(37, spec_of("round_robin"), "lab");
  config.seed = 5;
  config.step_count = 600;
  config.window = EvaluationWindow{60, 539};
  config.divergence_threshold = 50.0;  // some states pass it: the flag and message compared too
  std::vector<ControllerDelivery> deliveries;
  for (Step t = 1; t < config.step_count; ++t) {
    for (std::uint32_t k = 0; k < 37; ++k) {
      if ((t + k) % 7 == 0) deliveries.push_back({t, k, t - 1 - (t + k) % 3});
    }
  }
  std::vector<std::shared_ptr<const ErrorModel>> models;
  std::vector<const ErrorModel*> model_pointers;
  for (const LoopSetup& setup : config.loops) {
    models.push_back(std::make_shared<const ErrorModel>(setup.system.A(), setup.system.sigma(),
                                                        setup.design.control_cost_weight));
    model_pointers.push_back(models.back().get());
  }
  // A noiseless loop's model (tr(Σ) = 0, its nMSE 0 at every Δ) among the first four, which
  // the AVX2 code takes four at a time.
  models.push_back(std::make_shared<const ErrorModel>(config.loops[2].system.A(),
                                                      Matrix::Zero(1, 1)));
  model_pointers[2] = models.back().get();
  RunResult best, portable;
  for (RunResult* result : {&best, &portable}) {
    result->loops.resize(37);
    ASSERT_TRUE(replay_loops(config, 1, deliveries, replay_history_steps(deliveries, 37),
                             model_pointers, {}, kNeverStop, *result,
                             result == &best ? ReplayKernel::best : ReplayKernel::portable));
  }
  EXPECT_TRUE(best.diverged) << "no state passes the threshold: the flag is not compared";
  testing::expect_identical(portable, best);
}

// The first divergence is the first sampled: of the first step past the threshold, the loop
// of the smallest phase, of equal phases the lowest index. A threshold below 0 puts every
// state past it at step 0.
TEST(LoopReplay, FlagsTheFirstLargeStateInSamplingOrder) {
  SimulationConfig config = make_config(3, spec_of("round_robin"), "lab", {"easy", "mid", "hard"});
  config.step_count = 50;
  config.divergence_threshold = -1.0;
  const auto first_flagged = [&](const std::vector<TimeNs>& phases) {
    RunResult result;
    result.loops.resize(3);
    EXPECT_TRUE(replay_loops(config, 0, {}, 1, {}, phases, kNeverStop, result));
    EXPECT_TRUE(result.diverged);
    return result.divergence.substr(0, result.divergence.find(':'));
  };
  EXPECT_EQ(first_flagged({}), "loop 1 (easy) diverged at step 1");
  EXPECT_EQ(first_flagged({5, 5, 1}), "loop 3 (hard) diverged at step 1");
  EXPECT_EQ(first_flagged({5, 2, 2}), "loop 2 (mid) diverged at step 1");
}

}  // namespace
}  // namespace ncsmac::sim
