// bound_inputs against the simulator: on the ideal preset (one attempt per slot, no loss) no
// scheduler's simulated mean MSE goes below theory::scheduling_lower_bound of the same
// network, and the paper's pMEF comes within a few percent of it at N = 15.
#include "ncsmac/sim/bound_inputs.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "ncsmac/control/error_model.hpp"
#include "ncsmac/sim/confidence_interval.hpp"
#include "ncsmac/sim/simulator.hpp"
#include "sim/sim_test_support.hpp"

namespace ncsmac::sim {
namespace {

using testing::make_config;
using testing::spec_of;

TEST(BoundInputs, TablesAreEachLoopsMetricAndLinkSuccess) {
  SimulationConfig config = make_config(3, spec_of("round_robin"), "ideal", {"easy", "hard"});
  medium::LinkModel lossy;
  lossy.loss_probability = 0.25;
  config.loops[1].uplink = lossy;
  medium::LinkModel bursty;
  bursty.gilbert_elliott = medium::GilbertElliott{1.0, 0.1, 0.05, 0.9};
  config.loops[2].uplink = bursty;
  const auto loops = bound_loops(config, BoundMetric::mse, 40);
  ASSERT_EQ(loops.size(), 3u);
  EXPECT_EQ(loops[0].success_probability, 1.0);
  EXPECT_EQ(loops[1].success_probability, 0.75);
  EXPECT_EQ(loops[2].success_probability, 0.95);  // the better state's
  for (std::size_t i = 0; i < loops.size(); ++i) {
    const ErrorModel errors(config.loops[i].system.A(), config.loops[i].system.sigma());
    ASSERT_EQ(loops[i].metric_by_age.size(), 40u);
    EXPECT_EQ(loops[i].metric_by_age[0], errors.mse(1));
    EXPECT_EQ(loops[i].metric_by_age[39], errors.mse(40));
  }
  const auto nmse = bound_loops(config, BoundMetric::nmse, 5);
  const ErrorModel hard(config.loops[1].system.A(), config.loops[1].system.sigma());
  EXPECT_EQ(nmse[1].metric_by_age[4], hard.nmse(5));
  // A diverging metric's table stops before it overflows.
  const auto long_tables = bound_loops(config, BoundMetric::mse, 5000);
  EXPECT_LT(long_tables[1].metric_by_age.size(), 5000u);
  EXPECT_TRUE(std::isfinite(long_tables[1].metric_by_age.back()));
  EXPECT_THROW(bound_loops(config, BoundMetric::mse, 0), std::invalid_argument);
}

// Loops at 10 and 20 ms on a 10 ms network: the 20 ms loops' periods are 2 slots, their tables
// their own model's. On the ideal preset no simulated schedule (RR, MEF by MSE) goes below the
// bound of the same network.
TEST(BoundInputs, PerLoopPeriodsCountInSlotsOfTheNetworksPeriod) {
  for (const char* protocol : {"round_robin", "mef"}) {
    SCOPED_TRACE(protocol);
    mac::ProtocolSpec spec = spec_of(protocol);
    spec.metric = mac::RankingMetric::mse;
    SimulationConfig config;
    const double a = 1.21;  // the mid loop's A = 1.1 over two of its 10 ms steps
    const LtiSystem slow(Matrix::Constant(1, 1, a), Matrix::Constant(1, 1, 2.1),
                         Matrix::Constant(1, 1, 1.0), Matrix::Constant(1, 1, 100.0),
                         Matrix::Constant(1, 1, 1.0));
    for (int i = 0; i < 6; ++i) {
      config.loops.push_back(testing::loop_of("mid"));
      config.loops.push_back(LoopSetup{"slow", slow, design_lqr(slow), std::nullopt, 20 * kMillisecond});
    }
    config.sample_period = testing::kSlot;
    ASSERT_TRUE(apply_preset("ideal", spec, config));
    attach_protocol(spec, config);
    const auto loops = bound_loops(config, BoundMetric::mse, 400);
    EXPECT_EQ(loops[0].period_in_slots, 1.0);
    EXPECT_EQ(loops[1].period_in_slots, 2.0);
    EXPECT_DOUBLE_EQ(loops[1].metric_by_age[1], 1.0 + a * a);  // MSE(2) of the 20 ms model
    const double bound = theory::scheduling_lower_bound(loops).value;
    // The bound is on the long-run mean; a window's mean of a periodic schedule differs from
    // it by an edge term of order (schedule period / window). MEF by MSE here meets the bound:
    // 8e-5 below it on the paper's window of 2000 steps, 4.5e-6 above it on 50 times that
    // window, where the edge term is about 2e-6; hence the tolerance of 1e-5.
    config.step_count = 101'000;
    config.window = EvaluationWindow{1001, 101'000 - 1};
    const RunResult result = simulate(config, 0);
    std::printf("%s, 10 and 20 ms: simulated MSE %.7f, bound %.7f\n", protocol,
                result.network.mean_mse, bound);
    EXPECT_GE(result.network.mean_mse, bound * (1 - 1e-5));
  }
}

// A scalar loop x+ = a x + b u + w, w ~ N(0, s), stage cost q x² + r u², against the closed
// form: the DARE p = q + a²p − (abp)²/(r + b²p) is the quadratic b²p² + (r − a²r − qb²)p − qr = 0
// (its positive root), L = abp/(r + b²p), M = L²(r + b²p), C(Δ) = M s Σ_{d<Δ} a^{2d} and the LQG
// stage cost at age Δ is p s + C(Δ) (docs/control.md).
struct ScalarLqr {
  double p, gain, weight;  // the DARE's positive root, L and M
};
ScalarLqr scalar_lqr(double a, double b, double q, double r) {
  const double linear = r - a * a * r - q * b * b;
  const double p = (-linear + std::sqrt(linear * linear + 4 * b * b * q * r)) / (2 * b * b);
  const double gain = a * b * p / (r + b * b * p);
  return {p, gain, gain * gain * (r + b * b * p)};
}

TEST(BoundInputs, ControlAndLqgCostTablesMatchTheScalarClosedForm) {
  const double a = 1.1, b = 0.5, s = 0.3, q = 2.0, r = 0.7;
  SimulationConfig config = make_config(2, spec_of("round_robin"), "ideal", {"easy"});
  const LtiSystem scalar(Matrix::Constant(1, 1, a), Matrix::Constant(1, 1, b),
                         Matrix::Constant(1, 1, s), Matrix::Constant(1, 1, q),
                         Matrix::Constant(1, 1, r));
  config.loops[1] = LoopSetup{"scalar", scalar, design_lqr(scalar), std::nullopt};
  const auto [p, gain, weight] = scalar_lqr(a, b, q, r);
  const auto control = bound_loops(config, BoundMetric::control_cost, 30);
  const auto lqg = bound_loops(config, BoundMetric::lqg_cost, 30);
  double growth = 0;  // Σ_{d<Δ} a^{2d}
  for (Step age = 1; age <= 30; ++age) {
    growth += std::pow(a, 2.0 * static_cast<double>(age - 1));
    const auto k = static_cast<std::size_t>(age - 1);
    EXPECT_NEAR(control[1].metric_by_age[k], weight * s * growth, 1e-10 * weight * s * growth);
    EXPECT_NEAR(lqg[1].metric_by_age[k], p * s + weight * s * growth,
                1e-10 * (p * s + weight * s * growth));
  }
  EXPECT_EQ(bound_metric_named("lqg_cost"), BoundMetric::lqg_cost);
  EXPECT_EQ(bound_metric_named("cost"), std::nullopt);
  EXPECT_EQ(bound_metric_names(), "\"mse\", \"nmse\", \"control_cost\", \"lqg_cost\"");
}

// The budget c per sampling period, from the frames' airtimes of docs/wire-format.md: on the lab
// preset a data frame takes 3 ms, a poll 14 bytes at 32 µs per byte after a 192 µs preamble,
// and the gateway's turnaround is 192 µs.
TEST(BoundInputs, DeliveriesPerSamplePeriodFollowTheMechanism) {
  EXPECT_EQ(deliveries_per_sample_period(make_config(3, spec_of("round_robin"), "lab"),
                                         spec_of("round_robin")),
            1.0);
  mac::ProtocolSpec half_slots = spec_of("slotted_aloha");
  half_slots.slot_duration = testing::kSlot / 2;
  EXPECT_EQ(deliveries_per_sample_period(make_config(3, half_slots, "lab"), half_slots), 2.0);
  const double poll_exchange_ms = 0.192 + 14 * 0.032 + 0.192 + 3.0;
  EXPECT_NEAR(deliveries_per_sample_period(make_config(3, spec_of("pmef"), "lab"), spec_of("pmef")),
              10.0 / poll_exchange_ms, 1e-12);
  EXPECT_NEAR(deliveries_per_sample_period(make_config(3, spec_of("aloha"), "lab"), spec_of("aloha")),
              10.0 / 3.0, 1e-12);
  EXPECT_THROW(deliveries_per_sample_period(make_config(3, spec_of("aloha"), "lab"), spec_of("csma")),
               std::invalid_argument);
}

// The paper's loop classes (easy, mid, hard in turn), ideal preset, one repetition of 30 s:
// every scheduled protocol's mean MSE over steps 501..2500 is at least the bound (up to 0.5 %:
// the window is a finite average of a schedule that is periodic, or nearly, and may end part
// way through a period, which moves the mean by at most the period's share of the window),
// and pMEF is within 5 % of it (measured 3.4 % at N = 15).
TEST(BoundInputs, NoSimulatedSchedulerBeatsTheBound) {
  for (const std::size_t n : {std::size_t{3}, std::size_t{8}, std::size_t{15}}) {
    const SimulationConfig network = make_config(n, spec_of("round_robin"), "ideal",
                                                 {"easy", "mid", "hard"});
    const double bound = theory::scheduling_lower_bound(bound_loops(network, BoundMetric::mse,
                                                                    10'000))
                             .value;
    for (const char* protocol : {"round_robin", "mef", "wifresh", "pmef"}) {
      const SimulationConfig config = make_config(n, spec_of(protocol), "ideal",
                                                  {"easy", "mid", "hard"});
      const RunResult result = simulate(config, 1);
      const double mse = result.network.mean_mse;
      std::printf("N=%zu %s: mean MSE %.4f, bound %.4f, ratio %.4f\n", n, protocol, mse, bound,
                  mse / bound);
      EXPECT_GE(mse, bound * 0.995) << protocol << ", N = " << n;
      if (std::string(protocol) == "pmef") {
        EXPECT_LE(mse, bound * 1.05) << "N = " << n;
      }
    }
  }
}

// The LQG cost (the KPI mean_lqg_cost, an empirical mean of xᵀQx + uᵀRu and so noisy, unlike
// mean_mse which is a function of the ages): over 10 repetitions no scheduler's 99 % interval
// lies wholly below the lqg_cost bound, and ranking by the control cost comes close to it.
TEST(BoundInputs, NoSimulatedSchedulerBeatsTheLqgCostBound) {
  for (const std::size_t n : {std::size_t{3}, std::size_t{15}}) {
    const SimulationConfig network = make_config(n, spec_of("round_robin"), "ideal",
                                                 {"easy", "mid", "hard"});
    const double bound = theory::scheduling_lower_bound(
                             bound_loops(network, BoundMetric::lqg_cost, 10'000))
                             .value;
    for (const char* protocol : {"round_robin", "mef", "pmef"}) {
      mac::ProtocolSpec spec = spec_of(protocol);
      spec.metric = mac::RankingMetric::control_cost;
      const SimulationConfig config = make_config(n, spec, "ideal", {"easy", "mid", "hard"});
      std::vector<double> costs;
      for (std::uint64_t repetition = 0; repetition < 10; ++repetition) {
        costs.push_back(simulate(config, repetition).network.mean_lqg_cost);
      }
      const Estimate cost = estimate_mean(costs);
      std::printf("N=%zu %s (control_cost): mean LQG cost %.4f ± %.4f, bound %.4f, ratio %.4f\n",
                  n, protocol, cost.mean, cost.half_width, bound, cost.mean / bound);
      EXPECT_GE(cost.mean + cost.half_width, bound) << protocol << ", N = " << n;
    }
  }
}

// The LQG cost of a known periodic schedule: N hard loops (A = 1.2, B = Σ = R = 1, Q = 100) in
// round robin on the ideal preset, each served every N steps, so at every step the loops' ages
// are 1..N and the network's expected LQG cost is the closed form p + M Σ_{Δ=1..N} Σ(Δ) / N,
// Σ(Δ) = Σ_{d<Δ} 1.44^d, which the bound equals (identical loops: the relaxation is exact).
//   - N = 30: the simulated LQG cost (an empirical mean) meets it; its 99 % interval over 20
//     repetitions must hold it, widened by 1 % for the interval's own error at 20 samples.
//   - N = 250: each loop's state reaches |x| ≈ 1.2^250 ≈ 1e20 before its update, past 2^53
//     (9e15) noise standard deviations. A double then cannot hold x + w: the unit noise is
//     rounded away while the state is that large, which it stays for the first steps after
//     each delivery (u = −L x̂ shrinks it by A − BL = 0.0117 per step), so the next gap's error
//     misses its earliest and largest terms. The simulated LQG cost and estimation error come
//     out at about half their expectation (measured 0.53; at N = 1000 in docs/bound.md, with
//     |x| ≈ 1e40, 0.05): a limit of the simulator's arithmetic, not of the schedule or the
//     bound. The expectation from the ages (p + M · mean MSE) still equals the bound: that is
//     the LQG cost an exact simulation would converge to (docs/bound.md, "The LQG cost beyond
//     N = 15").
TEST(BoundInputs, LqgCostOfRoundRobinMeetsTheClosedFormUntilTheStateOutgrowsTheNoise) {
  const ScalarLqr hard = scalar_lqr(1.2, 1.0, 100.0, 1.0);
  for (const std::size_t n : {std::size_t{30}, std::size_t{250}}) {
    SCOPED_TRACE(n);
    SimulationConfig config = make_config(n, spec_of("round_robin"), "ideal", {"hard"});
    config.step_count = 5000;
    config.window = EvaluationWindow{1001, 4999};
    double sum_of_sigma = 0, sigma = 0;  // Σ_{Δ≤N} Σ(Δ), Σ(Δ)
    for (std::size_t age = 1; age <= n; ++age) {
      sigma = 1.0 + 1.44 * sigma;
      sum_of_sigma += sigma;
    }
    const double closed_form = hard.p + hard.weight * sum_of_sigma / static_cast<double>(n);
    const double bound = theory::scheduling_lower_bound(
                             bound_loops(config, BoundMetric::lqg_cost, 2 * n))
                             .value;
    EXPECT_NEAR(bound, closed_form, 1e-9 * closed_form);
    std::vector<double> costs, errors;
    double expected_from_ages = 0, mean_mse = 0;
    for (std::uint64_t repetition = 0; repetition < (n == 30 ? 20u : 4u); ++repetition) {
      const RunResult result = simulate(config, repetition);
      costs.push_back(result.network.mean_lqg_cost);
      errors.push_back(result.network.mean_estimation_error_sq);
      mean_mse = result.network.mean_mse;
      expected_from_ages = hard.p + hard.weight * mean_mse;
    }
    EXPECT_NEAR(expected_from_ages, closed_form, 1e-9 * closed_form);
    const Estimate cost = estimate_mean(costs);
    const Estimate error = estimate_mean(errors);
    std::printf("N=%zu hard loops, RR: LQG cost %.6g ± %.2g, closed form %.6g, ratio %.4f; "
                "estimation error %.6g, mean MSE %.6g, ratio %.4f\n",
                n, cost.mean, cost.half_width, closed_form, cost.mean / closed_form, error.mean,
                mean_mse, error.mean / mean_mse);
    if (n == 30) {
      EXPECT_NEAR(cost.mean, closed_form, cost.half_width + 0.01 * closed_form);
      EXPECT_NEAR(error.mean, mean_mse, error.half_width + 0.01 * mean_mse);
    } else {
      EXPECT_LT(cost.mean, 0.7 * closed_form);
      EXPECT_LT(error.mean, 0.7 * mean_mse);
    }
  }
}

}  // namespace
}  // namespace ncsmac::sim
