// Tests for src/control/scalar_loop_batch.cpp: every loop of a batch against a ControlLoop
// built from the same inputs, compared bit for bit at every step (state, estimate, input,
// age) and in its KPI means, under updates offered with random delays, losses, stale offers
// and long gaps that grow the input ring; and its input checks.
#include "ncsmac/control/scalar_loop_batch.hpp"

#include <bit>
#include <cstdint>
#include <gtest/gtest.h>
#include <memory>
#include <string>
#include <vector>

#include "ncsmac/control/control_loop.hpp"
#include "ncsmac/control/loop_catalogue.hpp"
#include "ncsmac/core/config_error.hpp"
#include "ncsmac/core/random_stream.hpp"

namespace ncsmac {
namespace {

constexpr std::uint64_t kSeed = 17;

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

struct Reference {
  LtiSystem system;
  LqrDesign design;
  std::shared_ptr<const ErrorModel> model;
};

Reference reference(const std::string& name) {
  LtiSystem system = builtin_loop_class(name).system;
  LqrDesign design = design_lqr(system);
  auto model = std::make_shared<const ErrorModel>(system.A(), system.sigma(),
                                                  design.control_cost_weight);
  return {std::move(system), std::move(design), std::move(model)};
}

// Loops of the three scalar classes; loop k's updates are delayed by 1..max_delay steps and
// lost with probability `loss` (draws from a stream of the test's own), some offered twice
// (the second offer is stale), and loop 2 gets none for the first `gap` steps.
void expect_same_as_control_loops(Step steps, Step max_delay, double loss, Step gap) {
  const std::vector<std::string> names = {"easy", "mid", "hard", "easy", "hard"};
  const EvaluationWindow window{steps / 5, steps - steps / 5};
  ScalarLoopBatch batch;
  std::vector<ControlLoop> loops;
  std::vector<Reference> refs;
  for (std::size_t k = 0; k < names.size(); ++k) {
    refs.push_back(reference(names[k]));
    const Reference& r = refs.back();
    const NoiseStream noise(kSeed, k + 1, 0);
    const double x0 = 0.25 * static_cast<double>(k);
    EXPECT_EQ(batch.add(r.system, r.design, noise, x0, window, r.model), k);
    loops.emplace_back(r.system, r.design, noise, Vector::Constant(1, x0), window, r.model);
  }
  ASSERT_EQ(batch.size(), names.size());
  RandomStream network(kSeed, StreamPurpose::test, 0, 0);
  struct Pending {
    Step arrives;  // offered just before the control of this step
    Step generated;
    double state;
  };
  std::vector<std::vector<Pending>> pending(names.size());
  for (Step t = 0; t < steps; ++t) {
    for (std::size_t k = 0; k < names.size(); ++k) {
      for (const Pending& p : pending[k]) {
        if (p.arrives != t) continue;
        const bool kept = loops[k].offer_update(p.generated, Vector::Constant(1, p.state));
        ASSERT_EQ(batch.offer_update(k, p.generated, p.state), kept) << k << " " << t;
      }
      std::erase_if(pending[k], [t](const Pending& p) { return p.arrives <= t; });
      ASSERT_EQ(batch.step(k), loops[k].step());
      const double x = batch.sample(k);
      ASSERT_EQ(bits(x), bits(loops[k].sample()(0))) << k << " " << t;
      loops[k].control();
      batch.control(k);
      ASSERT_EQ(bits(batch.estimate(k)), bits(loops[k].estimate()(0))) << k << " " << t;
      ASSERT_EQ(bits(batch.input(k)), bits(loops[k].input()(0))) << k << " " << t;
      ASSERT_EQ(batch.age(k), loops[k].age()) << k << " " << t;
      if (k == 2 && t < gap) continue;
      if (network.uniform01() < loss) continue;
      const Step delay = 1 + static_cast<Step>(network.below(static_cast<std::uint64_t>(max_delay)));
      pending[k].push_back({t + delay, t, x});
      if (network.uniform01() < 0.1) pending[k].push_back({t + delay + 1, t, x});  // stale
    }
  }
  for (std::size_t k = 0; k < names.size(); ++k) {
    const KpiMeans a = batch.metrics(k).means();
    const KpiMeans b = loops[k].metrics().means();
    EXPECT_EQ(bits(a.mean_aoi), bits(b.mean_aoi)) << k;
    EXPECT_EQ(bits(a.mean_mse), bits(b.mean_mse)) << k;
    EXPECT_EQ(bits(a.mean_nmse), bits(b.mean_nmse)) << k;
    EXPECT_EQ(bits(a.mean_estimation_error_sq), bits(b.mean_estimation_error_sq)) << k;
    EXPECT_EQ(bits(a.mean_lqg_cost), bits(b.mean_lqg_cost)) << k;
    EXPECT_EQ(a.max_aoi, b.max_aoi) << k;
    EXPECT_EQ(batch.metrics(k).samples(), loops[k].metrics().samples()) << k;
  }
}

TEST(ScalarLoopBatch, EveryStepAsControlLoopWithPromptUpdates) {
  expect_same_as_control_loops(600, 1, 0.0, 0);
}

TEST(ScalarLoopBatch, EveryStepAsControlLoopWithDelaysLossesAndStaleUpdates) {
  expect_same_as_control_loops(1500, 6, 0.3, 0);
}

// Loop 2 (hard) hears nothing for 200 steps: its ring grows from 8 slots past 128, then an
// update replays up to 6 steps.
TEST(ScalarLoopBatch, EveryStepAsControlLoopAcrossALongGap) {
  expect_same_as_control_loops(800, 6, 0.1, 200);
}

TEST(ScalarLoopBatch, RefusesAStateOfMoreThanOneEntry) {
  const LtiSystem pendulum = builtin_loop_class("pendulum").system;
  const LqrDesign design = design_lqr(pendulum);
  auto model = std::make_shared<const ErrorModel>(pendulum.A(), pendulum.sigma());
  ScalarLoopBatch batch;
  try {
    batch.add(pendulum, design, NoiseStream(kSeed, 1, 0), 0.0, {},
              model);
    FAIL() << "a 4-state loop was accepted";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("system"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("n = 4"), std::string::npos) << e.what();
  }
  EXPECT_EQ(batch.size(), 0u);
}

TEST(ScalarLoopBatch, RefusesANullErrorModel) {
  const Reference r = reference("easy");
  ScalarLoopBatch batch;
  EXPECT_THROW(batch.add(r.system, r.design, NoiseStream(kSeed, 1, 0),
                         0.0, {}, nullptr),
               std::invalid_argument);
}

}  // namespace
}  // namespace ncsmac
