// The simulator against closed-form theory (ideal preset) and its bookkeeping: counters,
// delivery shares, the per-step trace, divergence, invalid configurations.
#include "ncsmac/sim/simulator.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <thread>
#include <vector>

#include "ncsmac/sim/confidence_interval.hpp"
#include "ncsmac/experiment/repetitions.hpp"
#include "ncsmac/theory/aoi_formulas.hpp"
#include "sim/sim_test_support.hpp"

namespace ncsmac::sim {
namespace {

using experiment::run_repetitions;
using testing::all_protocols;
using testing::kSlot;
using testing::make_config;
using testing::spec_of;
using testing::standard_error;

std::vector<double> network_ages(const std::vector<RunResult>& runs) {
  std::vector<double> ages;
  for (const RunResult& r : runs) ages.push_back(r.network.mean_aoi);
  return ages;
}

// RR under the ideal preset: loop i sends the update of step s in slot s ≡ i − 1 (mod N), it
// arrives at the end of the slot, before the sample of step s + 1, so the loop's AoI cycles
// 1, 2, ..., N from the first frame on (the schedule continues across beacon frames). Over a
// window of whole cycles the time average is exactly (N + 1)/2 (the default window of 2000
// steps is not a multiple of every N, which would leave an edge term of up to N²/8/2000).
TEST(SimulatorTheory, RoundRobinMeanAoiIsExactlyHalfOfNPlusOne) {
  for (int n = 2; n <= 15; ++n) {
    SCOPED_TRACE("N = " + std::to_string(n));
    SimulationConfig config = make_config(static_cast<std::size_t>(n), spec_of("round_robin"));
    const Step cycles = 30;
    config.window = EvaluationWindow{101, 100 + cycles * n};
    config.step_count = config.window.last + 1;
    const RunResult result = simulate(config, 0);
    const double expected = theory::round_robin_mean_aoi(n);
    EXPECT_DOUBLE_EQ(expected, (n + 1) / 2.0);
    EXPECT_NEAR(result.network.mean_aoi, expected, 1e-9);
    EXPECT_EQ(result.network.max_aoi, n);
    EXPECT_EQ(result.collisions, 0u);
    for (const LoopResult& loop : result.loops) {
      EXPECT_NEAR(loop.mean_aoi, expected, 1e-9);
      EXPECT_EQ(loop.max_aoi, n);
    }
  }
}

// SA under the ideal preset is the Bernoulli model of eq. AoISA exactly: every node holds the
// fresh sample of the slot's step at each slot start, sends it with probability p, and it gets
// through iff no other node sends. Mean AoI 1/(p (1 − p)^(N − 1)).
// Tolerance: 4 standard errors of the mean over 40 repetitions (seed 1; each the network mean
// over 2000 steps, SE 0.7–1.2 % of the mean); under the model a 4-SE miss has probability
// < 1e-3 (t with 39 df). An AoI one step off (+1) would fail at each N.
TEST(SimulatorTheory, SlottedAlohaMeetsAoiFormula) {
  // SA_REPS=1000 tightens the check (measured: 6.756 / 12.216 / 25.803 against 6.750 / 12.207 /
  // 25.812, within 1 SE of 0.1 %).
  const std::size_t kSaReps = std::getenv("SA_REPS") ? std::stoul(std::getenv("SA_REPS")) : 40;
  for (const int n : {3, 5, 10}) {
    SCOPED_TRACE("N = " + std::to_string(n));
    mac::ProtocolSpec spec = spec_of("slotted_aloha");
    const double p = 1.0 / n;
    spec.access_probability = p;
    const SimulationConfig config = make_config(static_cast<std::size_t>(n), spec);
    const std::vector<double> ages = network_ages(run_repetitions(config, kSaReps, 2));
    const Estimate estimate = estimate_mean(ages);
    const double se = standard_error(ages);
    const double expected = theory::slotted_aloha_mean_aoi(n, p);
    RecordProperty("mean_aoi_N" + std::to_string(n), std::to_string(estimate.mean));
    std::printf("SA N=%d: sim %.4f ± %.4f (SE), theory %.4f\n", n, estimate.mean, se, expected);
    EXPECT_NEAR(estimate.mean, expected, 4.0 * se);
    EXPECT_GT(se, 0.0);
    EXPECT_LT(se, 0.05 * expected);  // the check has teeth: the SE is a few % at most
  }
}

// ADRA (N = 5) against the renewal/mean-field formula at small p, where docs/theory.md records
// gaps of −0.6 … −0.1 % in a 2·10⁶-slot Monte Carlo and sets ±1.5 %. The node's threshold counts
// the AoI one step later than the theory's (mac/adra_node.hpp), so theory δ runs as node δ + 1;
// explicit values go to the node unchanged. Tolerance: 1.5 % of the formula plus 4 SE of the
// mean over 48 repetitions (seed 1; SE 0.6–0.8 %): 4–5 % in all.
// Data airtime slot − 2 µs, not the preset's slot − 1 µs: with a full slot the ACK of the last
// slot of a beacon frame (1 µs from the data frame's end) delays the next beacon by 1 µs, the
// nodes move their slot grid by that microsecond, and for the rest of that frame every update
// arrives 1 µs after the next sampling instant (one step older): +5 … +8 % over the formula
// at these points (measured: 13.27 / 11.64 / 10.69 against 12.30 / 10.93 / 10.18).
// docs/calibration.md, "ideal".
TEST(SimulatorTheory, AdraMeetsAoiFormulaAtSmallAccessProbability) {
  struct Point {
    int delta;  // theory δ
    double p;
  };
  const int n = 5;
  for (const Point point : {Point{2, 0.3}, Point{3, 0.3}, Point{4, 0.2}}) {
    SCOPED_TRACE("delta = " + std::to_string(point.delta) + ", p = " + std::to_string(point.p));
    mac::ProtocolSpec spec = spec_of("adra");
    spec.age_threshold = point.delta + 1;
    spec.access_probability = point.p;
    const mac::ProtocolSpec used = mac::ProtocolFactory(spec, {n, kSlot}).spec();
    EXPECT_EQ(used.age_threshold, point.delta + 1);
    EXPECT_EQ(used.access_probability, point.p);
    SimulationConfig config = make_config(n, spec);  // ideal: data, ACK and beacon fit a slot
    const std::vector<double> ages = network_ages(run_repetitions(config, 48, 2));
    const double mean = estimate_mean(ages).mean;
    const double se = standard_error(ages);
    const double expected = theory::adra_mean_aoi(n, point.delta, point.p);
    std::printf("ADRA N=%d delta=%d p=%.2f: sim %.4f ± %.4f (SE), theory %.4f (%+.2f %%)\n", n,
                point.delta, point.p, mean, se, expected, 100.0 * (mean / expected - 1.0));
    EXPECT_NEAR(mean, expected, 0.015 * expected + 4.0 * se);
  }
}

// Pure ALOHA with random phases and no jitter: every node sends each sample at its phase for τ,
// so node i's frames all survive iff no other node's phase lies within ±τ of its own (on the
// circle of one period T): probability (1 − 2τ/T)^(N − 1) for independent uniform phases. Phases
// are drawn per repetition, so the delivery ratio over many short repetitions estimates it.
// Ratio = deliveries / frames whose outcome is known (the frames still on the air when the run
// ends have none). Edge effect: a node's first frame has no earlier-period neighbour to collide
// with, a bias of order 1/(2·40 steps)·P(collision) ≈ 0.5 %, well under the tolerance. Tolerance: 4 SE of the mean of the per-repetition ratios (independent
// repetitions; the nodes within one are correlated). Against Abramson's e^(−2G), G = Nτ/T
// (Poisson arrivals, N instead of N − 1 others), only loosely: within 0.1.
TEST(SimulatorTheory, PureAlohaDeliveryRatioMatchesPhaseOverlapProbability) {
  struct Point {
    std::size_t n;
    DurationNs airtime;
  };
  for (const Point point : {Point{3, 1 * kMillisecond}, Point{6, 500 * kMicrosecond}}) {
    SCOPED_TRACE("N = " + std::to_string(point.n));
    SimulationConfig config = make_config(point.n, spec_of("aloha"));
    config.phases = PhaseMode::random;
    config.data_airtime = point.airtime;
    config.step_count = 40;
    config.window = EvaluationWindow{1, 39};
    const std::vector<RunResult> runs = run_repetitions(config, 1500, 2);
    std::vector<double> ratios;
    std::uint64_t sent = 0;
    std::uint64_t delivered = 0;
    for (const RunResult& run : runs) {
      std::uint64_t resolved = 0;
      std::uint64_t ok = 0;
      for (const LoopResult& loop : run.loops) {
        resolved += loop.deliveries + loop.collisions + loop.link_losses + loop.half_duplex_losses;
        ok += loop.deliveries;
        EXPECT_EQ(loop.link_losses + loop.half_duplex_losses, 0u);
        // The frame of the last sample would start in the same nanosecond, after the run's
        // last event: 39 or 40 frames per node.
        EXPECT_GE(loop.transmissions, 39u);
        EXPECT_LE(loop.transmissions, 40u);
      }
      sent += resolved;
      delivered += ok;
      ratios.push_back(static_cast<double>(ok) / static_cast<double>(resolved));
    }
    const double ratio = static_cast<double>(delivered) / static_cast<double>(sent);
    const double se = standard_error(ratios);
    const double tau_over_t = static_cast<double>(point.airtime) / static_cast<double>(kSlot);
    const double expected = std::pow(1.0 - 2.0 * tau_over_t, static_cast<double>(point.n - 1));
    const double abramson =
        theory::pure_aloha_success_probability(static_cast<double>(point.n) * tau_over_t);
    std::printf("ALOHA N=%zu tau/T=%.3f: sim %.4f ± %.4f (SE), (1-2tau/T)^(N-1) %.4f, "
                "e^-2G %.4f\n",
                point.n, tau_over_t, ratio, se, expected, abramson);
    EXPECT_NEAR(ratio, expected, 4.0 * se);
    EXPECT_LT(se, 0.02);
    EXPECT_NEAR(ratio, abramson, 0.1);
  }
}

// Nodes act in a frame's first slot only after its beacon, so on the lab preset (beacons
// delayed by the GW's 0.5 ms + U[0, 1 ms] and 2.4 ms of airtime) no RR or slotted ALOHA node
// sends while the GW sends a beacon. Without the rule RR lost 8.9 and SA 7.6 data frames per
// 30 s repetition to half-duplex at N = 15 (docs/calibration.md); over these 3 × 30 s the
// expected count without it is ≈ 25, so a single loss already means the rule is broken.
TEST(Simulator, OnTheLabPresetNoSlottedNodeSendsOverABeacon) {
  for (const char* name : {"round_robin", "slotted_aloha"}) {
    SCOPED_TRACE(name);
    const SimulationConfig config = make_config(15, spec_of(name), "lab", {"easy", "mid", "hard"});
    std::uint64_t half_duplex = 0;
    std::uint64_t delivered = 0;
    for (const RunResult& run : run_repetitions(config, 3, 2)) {
      for (const LoopResult& loop : run.loops) half_duplex += loop.half_duplex_losses;
      delivered += run.deliveries;
    }
    EXPECT_GT(delivered, 3000u);
    EXPECT_EQ(half_duplex, 0u);
  }
}

// Per loop: nothing is delivered that was not sent, and every data frame that reached its end
// has exactly one outcome at the GW; the frames still on the air (or queued behind the radio's
// processing delay) when the last sample is taken have none yet, at most two per node here (one
// sample per 10 ms against 3 ms frames and ≤ 3.5 ms of delay). Network counters are the sums,
// plus the GW's own frames in `transmissions`.
TEST(Simulator, CountersAddUpForEveryProtocol) {
  for (const std::string& name : all_protocols()) {
    SCOPED_TRACE(std::string(name));
    SimulationConfig config = make_config(5, spec_of(name), "lab", {"easy", "mid", "hard"});
    config.step_count = 300;
    config.traced_loops = {3};
    config.window = EvaluationWindow{51, 299};
    // ALOHA's hard loop passes the default threshold (|x|^2 > 1e10) within these 300 steps
    // (the run goes on, flagged); the test wants unflagged whole runs, so only a non-finite
    // state would flag one here.
    config.divergence_threshold = std::numeric_limits<double>::infinity();
    const RunResult result = simulate(config, 3);
    std::uint64_t sent = 0;
    std::uint64_t delivered = 0;
    std::uint64_t collided = 0;
    double shares = 0;
    for (const LoopResult& loop : result.loops) {
      const std::uint64_t resolved =
          loop.deliveries + loop.collisions + loop.link_losses + loop.half_duplex_losses;
      EXPECT_LE(loop.deliveries, loop.transmissions);
      EXPECT_LE(resolved, loop.transmissions);
      EXPECT_LE(loop.transmissions - resolved, 2u);
      EXPECT_EQ(loop.link_losses, 0u);  // the lab preset has no independent link loss
      sent += loop.transmissions;
      delivered += loop.deliveries;
      collided += loop.collisions;
      shares += loop.delivery_share;
      EXPECT_EQ(loop.delivery_share, static_cast<double>(loop.deliveries) /
                                         static_cast<double>(result.deliveries));
    }
    EXPECT_GT(delivered, 0u);
    EXPECT_EQ(result.deliveries, delivered);
    EXPECT_EQ(result.collisions, collided);
    EXPECT_NEAR(shares, 1.0, 1e-12);
    if (name == "aloha") {
      EXPECT_EQ(result.transmissions, sent);  // no beacons, polls or ACKs
    } else {
      EXPECT_GT(result.transmissions, sent);
    }
    const bool polling = name == "wifresh" || name == "pmef";
    EXPECT_EQ(result.poll_round_trips > 0, polling);
    if (polling) {
      EXPECT_LE(result.poll_round_trips, result.deliveries);
      EXPECT_GT(result.mean_poll_round_trip_ms, 3.0);  // at least the 3 ms answer
      EXPECT_LE(result.mean_poll_round_trip_ms, result.max_poll_round_trip_ms);
      EXPECT_LT(result.max_poll_round_trip_ms, 12.0);  // an answer after the timeout is no round trip
    }
    EXPECT_FALSE(result.diverged);
    EXPECT_EQ(result.steps_simulated, config.step_count);
  }
}

// simulate is a pure function of (config, repetition), bit for bit, for every protocol (lab
// preset: random phases, jitter, capture, all drawn from the seeded streams).
TEST(Simulator, SameRepetitionGivesBitIdenticalResults) {
  for (const std::string& name : all_protocols()) {
    SCOPED_TRACE(std::string(name));
    SimulationConfig config = make_config(5, spec_of(name), "lab", {"easy", "mid", "hard"});
    config.step_count = 300;
    config.window = EvaluationWindow{51, 299};
    config.traced_loops = {1, 4};
    const RunResult first = simulate(config, 7);
    const RunResult second = simulate(config, 7);
    testing::expect_identical(first, second);
    const RunResult other = simulate(config, 8);
    EXPECT_NE(first.network.mean_lqg_cost, other.network.mean_lqg_cost);
    config.seed = 2;
    EXPECT_NE(first.network.mean_lqg_cost, simulate(config, 7).network.mean_lqg_cost);
  }
}

TEST(Simulator, DeliverySharesAreZeroWithoutDeliveries) {
  mac::ProtocolSpec spec = spec_of("slotted_aloha");
  spec.access_probability = 0.0;
  SimulationConfig config = make_config(3, spec);
  config.step_count = 100;
  config.window = EvaluationWindow{1, 99};
  const RunResult result = simulate(config, 0);
  EXPECT_EQ(result.deliveries, 0u);
  for (const LoopResult& loop : result.loops) {
    EXPECT_EQ(loop.transmissions, 0u);
    EXPECT_EQ(loop.delivery_share, 0.0);
    EXPECT_EQ(loop.max_aoi, 99);  // nothing arrives: Δ[t] = t
  }
}

// The trace of a traced loop has one row per step; x̂ is the controller's estimator
// x̂[t] = A^Δ x[t − Δ] + Σ_{q=1..Δ} A^{q−1} B u[t − q] (scalar mid loop: A = 1.1, B = 1), with
// x[0] = 0 known (Δ[t] ≤ t); Δ ≥ 1 always; u = −L x̂.
TEST(Simulator, TraceRecordsStateEstimateAndInputConsistentWithAge) {
  mac::ProtocolSpec spec = spec_of("slotted_aloha");
  spec.access_probability = 0.3;
  SimulationConfig config = make_config(3, spec, "ideal", {"easy", "mid"});
  config.step_count = 400;
  config.window = EvaluationWindow{1, 399};
  config.traced_loops = {2};
  const RunResult result = simulate(config, 1);
  const LoopClass mid = builtin_loop_class("mid");
  const double a = mid.system.A()(0, 0);
  const double b = mid.system.B()(0, 0);
  const double gain = design_lqr(mid.system).L(0, 0);
  ASSERT_EQ(result.trace.size(), 400u);
  std::vector<double> x;
  std::vector<double> u;
  Step max_age = 0;
  for (std::size_t i = 0; i < result.trace.size(); ++i) {
    const TraceRow& row = result.trace[i];
    ASSERT_EQ(row.loop, 2);
    ASSERT_EQ(row.step, static_cast<Step>(i));
    ASSERT_EQ(row.state.size(), 1u);
    ASSERT_EQ(row.estimate.size(), 1u);
    ASSERT_EQ(row.input.size(), 1u);
    x.push_back(row.state[0]);
    u.push_back(row.input[0]);
  }
  EXPECT_EQ(x[0], 0.0);
  for (std::size_t i = 1; i < result.trace.size(); ++i) {
    const TraceRow& row = result.trace[i];
    ASSERT_GE(row.age, 1) << "step " << row.step;
    ASSERT_LE(row.age, row.step);
    max_age = std::max(max_age, row.age);
    const auto t = static_cast<std::size_t>(row.step);
    const auto nu = t - static_cast<std::size_t>(row.age);
    double estimate = std::pow(a, static_cast<double>(row.age)) * x[nu];
    for (std::size_t q = 1; q <= static_cast<std::size_t>(row.age); ++q) {
      estimate += std::pow(a, static_cast<double>(q - 1)) * b * u[t - q];
    }
    ASSERT_NEAR(row.estimate[0], estimate, 1e-9 * (1.0 + std::abs(estimate))) << "step " << t;
    ASSERT_NEAR(row.input[0], -gain * row.estimate[0], 1e-12 * (1.0 + std::abs(row.input[0])));
  }
  EXPECT_GT(max_age, 2);  // SA at p = 0.3 produces varied ages, not a trivial trace
}

TEST(Simulator, UntracedRunsHaveNoTrace) {
  SimulationConfig config = make_config(2, spec_of("round_robin"));
  config.step_count = 50;
  EXPECT_TRUE(simulate(config, 0).trace.empty());
  config.traced_loops = {1, 2};
  EXPECT_EQ(simulate(config, 0).trace.size(), 100u);
}

// A hard loop (A = 1.2) that never gets an update runs open loop (x̂ stays at the known x[0] = 0,
// so u = 0): x[t] is a sum of unit-variance noise with E x[t]² = (1.44^t − 1) / 0.44, which
// passes the default threshold 1e10 at t ≈ 61 and the largest double (1.8e308) at t ≈ 1946.
// A χ²₁ factor of 1e-3 .. 10 (seed 1 is well inside) moves each by −7 .. +19 steps, so
// 30 .. 120 fails only for another threshold, and 1900 .. 2000 only for a run that ends at
// the flag instead of going on until the state overflows.
TEST(Simulator, DivergedLoopIsFlaggedAndTheRunGoesOnUntilTheStateOverflows) {
  mac::ProtocolSpec spec = spec_of("slotted_aloha");
  spec.access_probability = 1e-12;
  SimulationConfig config = make_config(2, spec, "ideal", {"easy", "hard"});
  config.step_count = 3000;
  EXPECT_EQ(config.divergence_threshold, kDefaultDivergenceThreshold);
  EXPECT_EQ(kDefaultDivergenceThreshold, 1e10);
  const RunResult result = simulate(config, 0);
  EXPECT_TRUE(result.diverged);
  const std::size_t at = result.divergence.find("diverged at step ");
  ASSERT_NE(at, std::string::npos) << result.divergence;
  const long flagged_step = std::strtol(result.divergence.c_str() + at + 17, nullptr, 10);
  EXPECT_GT(flagged_step, 30) << result.divergence;
  EXPECT_LT(flagged_step, 120) << result.divergence;
  EXPECT_GT(result.steps_simulated, 1900);
  EXPECT_LT(result.steps_simulated, 2000);
  EXPECT_NE(result.divergence.find("loop 2"), std::string::npos) << result.divergence;
  EXPECT_NE(result.divergence.find("hard"), std::string::npos) << result.divergence;
  EXPECT_EQ(result.deliveries, 0u);
}

// The threshold is the config's: with |x|² > 4 counting as diverged, even a served easy loop
// (unit plant noise) is flagged within a few hundred steps, and the message names loop and
// step; its state stays finite, so the run goes on to its end.
TEST(Simulator, DivergenceThresholdIsConfigurable) {
  SimulationConfig config = make_config(3, spec_of("round_robin"));
  config.step_count = 3000;
  config.divergence_threshold = 4.0;
  const RunResult result = simulate(config, 0);
  ASSERT_TRUE(result.diverged);
  EXPECT_EQ(result.steps_simulated, 3000);
  EXPECT_NE(result.divergence.find("loop "), std::string::npos);
  EXPECT_NE(result.divergence.find("easy"), std::string::npos);
  EXPECT_NE(result.divergence.find("step "), std::string::npos);
}

TEST(Simulator, StableLoopsDoNotDiverge) {
  SimulationConfig config = make_config(2, spec_of("round_robin"), "ideal", {"hard"});
  config.step_count = 1000;
  const RunResult result = simulate(config, 0);
  EXPECT_FALSE(result.diverged);
  EXPECT_TRUE(result.divergence.empty());
  EXPECT_EQ(result.steps_simulated, 1000);
}

TEST(Simulator, ARaisedStopFlagAbandonsTheRun) {
  SimulationConfig config = make_config(3, spec_of("pmef"));
  config.step_count = 3000;
  const std::atomic<bool> stop{true};
  EXPECT_THROW(simulate(config, 0, stop), SimulationStopped);
}

TEST(Simulator, AnUnraisedStopFlagChangesNothing) {
  SimulationConfig config = make_config(3, spec_of("adra"));
  config.step_count = 600;
  config.window = EvaluationWindow{101, 599};
  const std::atomic<bool> stop{false};
  testing::expect_identical(simulate(config, 2, stop), simulate(config, 2));
}

// A run of 10^8 steps (hours) is stopped from another thread 100 ms in; it reads the flag
// every sampling period of simulated time (microseconds of CPU for 3 loops), so 10 s is a
// bound that a loaded host meets by far and a run that ignores the flag cannot.
TEST(Simulator, AStopFlagRaisedDuringTheRunEndsItPromptly) {
  SimulationConfig config = make_config(3, spec_of("round_robin"));
  config.step_count = 100'000'000;
  config.window = EvaluationWindow{11, 149};
  std::atomic<bool> stop{false};
  const auto start = std::chrono::steady_clock::now();
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    stop = true;
  });
  EXPECT_THROW(simulate(config, 0, stop), SimulationStopped);
  stopper.join();
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 10.0);
}

TEST(Simulator, InvalidConfigurationsThrow) {
  const SimulationConfig valid = make_config(2, spec_of("round_robin"));
  SimulationConfig no_loops = valid;
  no_loops.loops.clear();
  EXPECT_THROW(simulate(no_loops, 0), std::invalid_argument);
  SimulationConfig no_node = valid;
  no_node.make_node = nullptr;
  EXPECT_THROW(simulate(no_node, 0), std::invalid_argument);
  SimulationConfig no_gateway = valid;
  no_gateway.make_gateway = nullptr;
  EXPECT_THROW(simulate(no_gateway, 0), std::invalid_argument);
  SimulationConfig no_period = valid;
  no_period.sample_period = 0;
  EXPECT_THROW(simulate(no_period, 0), std::invalid_argument);
}

// docs/calibration.md: under the lab preset the poll round trip (poll on the air, node
// processing 0.5 + U[0, 3] ms, the 3 ms answer) is 4–10 ms, under one 10 ms slot.
TEST(Simulator, LabPollRoundTripIsUnderOneSlot) {
  for (const std::string_view name : {"wifresh", "pmef"}) {
    SCOPED_TRACE(std::string(name));
    SimulationConfig config = make_config(5, spec_of(name), "lab", {"easy", "mid", "hard"});
    config.step_count = 300;
    config.window = EvaluationWindow{51, 299};
    const RunResult result = simulate(config, 0);
    std::printf("%s lab poll RTT: mean %.3f ms, max %.3f ms over %llu\n",
                std::string(name).c_str(), result.mean_poll_round_trip_ms,
                result.max_poll_round_trip_ms,
                static_cast<unsigned long long>(result.poll_round_trips));
    EXPECT_GT(result.poll_round_trips, 100u);
    EXPECT_GE(result.mean_poll_round_trip_ms, 4.0);
    EXPECT_LE(result.max_poll_round_trip_ms, 10.0);
  }
}

// Under the ideal preset a poll takes 1 µs on the air and its answer the rest of the 10 ms slot,
// with no processing delay, turnaround or loss: the GW, which measures from its poll to the
// answer's end (mac::MacStats), sees every round trip take exactly one slot, and no poll times
// out (12 ms) or is answered late.
TEST(Simulator, IdealPollRoundTripIsOneSlot) {
  for (const std::string_view name : {"wifresh", "pmef"}) {
    SCOPED_TRACE(std::string(name));
    SimulationConfig config = make_config(3, spec_of(name), "ideal", {"easy", "mid", "hard"});
    config.step_count = 200;
    config.window = EvaluationWindow{51, 199};
    const RunResult result = simulate(config, 0);
    EXPECT_EQ(result.poll_round_trips, result.deliveries);
    EXPECT_GT(result.poll_round_trips, 190u);
    EXPECT_EQ(result.mean_poll_round_trip_ms, 10.0);
    EXPECT_EQ(result.max_poll_round_trip_ms, 10.0);
    EXPECT_EQ(result.poll_timeouts, 0u);
    EXPECT_EQ(result.late_poll_answers, 0u);
  }
}

// MEF ranking by AoI with identical loops under the ideal preset: greedy max-age-first with
// ties to the lowest id serves the loops in turn, so it meets RR's (N + 1)/2.
TEST(SimulatorTheory, MefByAgeWithIdenticalLoopsIsRoundRobin) {
  for (const int n : {3, 5}) {
    mac::ProtocolSpec spec = spec_of("mef");
    spec.metric = mac::RankingMetric::age;
    SimulationConfig config = make_config(static_cast<std::size_t>(n), spec);
    config.window = EvaluationWindow{101, 100 + 60 * n};
    config.step_count = config.window.last + 1;
    const RunResult result = simulate(config, 0);
    std::printf("MEF(age) N=%d: %.6f\n", n, result.network.mean_aoi);
    EXPECT_NEAR(result.network.mean_aoi, (n + 1) / 2.0, 1e-9);
  }
}

// Polling under the ideal preset: a poll (1 µs) and its answer (slot − 1 µs) take exactly one
// sampling period, the next poll starts as the answer ends (before that instant's sample is
// taken, so the answer to it carries the fresh sample), and every answer arrives just before the
// next sampling instant. With identical, always reliable loops argmax r·Δ̃ (WiFresh) and pMEF by
// AoI serve the loops in turn: (N + 1)/2 as RR.
TEST(SimulatorTheory, PollingByAgeWithIdenticalLoopsIsRoundRobin) {
  for (const std::string_view name : {"wifresh", "pmef"}) {
    for (const int n : {3, 5}) {
      SCOPED_TRACE(std::string(name) + " N = " + std::to_string(n));
      mac::ProtocolSpec spec = spec_of(name);
      spec.metric = mac::RankingMetric::age;
      SimulationConfig config = make_config(static_cast<std::size_t>(n), spec);
      config.window = EvaluationWindow{101, 100 + 60 * n};
      config.step_count = config.window.last + 1;
      const RunResult result = simulate(config, 0);
      std::printf("%s(age) ideal N=%d: %.6f\n", std::string(name).c_str(), n,
                  result.network.mean_aoi);
      EXPECT_NEAR(result.network.mean_aoi, (n + 1) / 2.0, 1e-9);
    }
  }
}

}  // namespace
}  // namespace ncsmac::sim
