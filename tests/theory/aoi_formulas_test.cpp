// Closed-form AoI references: their algebra, the optima they imply, and Monte-Carlo runs of
// the idealised slotted model (written here, independent of the simulator) that they describe.
//
// The table in docs/theory.md comes from
//   theory_tests --gtest_also_run_disabled_tests --gtest_filter='*PrintAdraOptimumTable'
#include "ncsmac/theory/aoi_formulas.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <vector>

#include "ncsmac/core/random_stream.hpp"

namespace ncsmac::theory {
namespace {

// The idealised slotted model: in each slot every node whose AoI (at the start of the slot)
// is at least δ transmits with probability p; the slot succeeds iff exactly one transmits,
// whose AoI becomes 1 while everyone else's grows by one. δ = 1 is slotted ALOHA. Returns
// the network-wide mean AoI over `slots` slots (after a warm-up) and its standard error from
// `batches` batch means.
struct MonteCarloEstimate {
  double mean = 0.0;
  double standard_error = 0.0;
};

MonteCarloEstimate simulate_threshold_aloha(int n, int delta, double p, long slots,
                                            std::uint64_t seed, int batches = 100) {
  RandomStream rng(seed, StreamPurpose::test, static_cast<std::uint64_t>(n * 1000 + delta));
  std::vector<long> age(static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < age.size(); ++i) age[i] = static_cast<long>(i) + 1;  // staggered
  const auto step = [&]() {
    int transmitters = 0;
    std::size_t sender = 0;
    for (std::size_t i = 0; i < age.size(); ++i) {
      if (age[i] >= delta && rng.bernoulli(p)) {
        ++transmitters;
        sender = i;
      }
    }
    long total = 0;
    for (std::size_t i = 0; i < age.size(); ++i) {
      age[i] = (transmitters == 1 && i == sender) ? 1 : age[i] + 1;
      total += age[i];
    }
    return total;
  };
  for (int warm_up = 0; warm_up < 10'000; ++warm_up) (void)step();
  const long batch_slots = slots / batches;
  std::vector<double> batch_means;
  for (int b = 0; b < batches; ++b) {
    double sum = 0.0;
    for (long t = 0; t < batch_slots; ++t) sum += static_cast<double>(step());
    batch_means.push_back(sum / (static_cast<double>(batch_slots) * static_cast<double>(n)));
  }
  double mean = 0.0;
  for (double m : batch_means) mean += m;
  mean /= static_cast<double>(batches);
  double variance = 0.0;
  for (double m : batch_means) variance += (m - mean) * (m - mean);
  variance /= static_cast<double>(batches - 1);
  return {mean, std::sqrt(variance / static_cast<double>(batches))};
}

double adra_map(int n, int delta, double p, double q) {
  return std::pow(1.0 - p / (delta * p * q + 1.0 - p * q), n - 1);
}

TEST(RoundRobin, MeanAoiIsHalfOfNPlusOne) {
  EXPECT_DOUBLE_EQ(round_robin_mean_aoi(1), 1.0);
  EXPECT_DOUBLE_EQ(round_robin_mean_aoi(4), 2.5);
  EXPECT_DOUBLE_EQ(round_robin_mean_aoi(15), 8.0);
  EXPECT_THROW((void)round_robin_mean_aoi(0), std::invalid_argument);
}

TEST(SlottedAloha, ClosedForm) {
  EXPECT_DOUBLE_EQ(slotted_aloha_mean_aoi(1, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(slotted_aloha_mean_aoi(1, 0.25), 4.0);
  EXPECT_DOUBLE_EQ(slotted_aloha_mean_aoi(2, 0.5), 4.0);
  EXPECT_DOUBLE_EQ(slotted_aloha_mean_aoi(3, 1.0 / 3.0), 6.75);  // 3 · (3/2)²
  EXPECT_EQ(slotted_aloha_mean_aoi(3, 1.0), std::numeric_limits<double>::infinity());
  EXPECT_THROW((void)slotted_aloha_mean_aoi(3, 0.0), std::invalid_argument);
  EXPECT_THROW((void)slotted_aloha_mean_aoi(3, 1.5), std::invalid_argument);
  EXPECT_THROW((void)slotted_aloha_mean_aoi(0, 0.5), std::invalid_argument);
}

TEST(SlottedAloha, OneOverNIsTheMinimumOverAGrid) {
  for (int n : {2, 3, 5, 7, 15, 50}) {
    const double p_star = slotted_aloha_optimal_p(n);
    EXPECT_DOUBLE_EQ(p_star, 1.0 / n);
    const double at_optimum = slotted_aloha_mean_aoi(n, p_star);
    double grid_min = std::numeric_limits<double>::infinity();
    double grid_argmin = 0.0;
    for (int k = 1; k <= 100'000; ++k) {
      const double p = k / 100'000.0;
      const double value = slotted_aloha_mean_aoi(n, p);
      if (value < grid_min) {
        grid_min = value;
        grid_argmin = p;
      }
    }
    EXPECT_LE(at_optimum, grid_min * (1.0 + 1e-15)) << "N = " << n;
    EXPECT_NEAR(grid_argmin, p_star, 1e-5) << "N = " << n;
  }
}

TEST(SlottedAloha, OptimalMeanAoiApproachesENTimesN) {
  const int n = 1000;
  const double value = slotted_aloha_mean_aoi(n, slotted_aloha_optimal_p(n));
  EXPECT_NEAR(value / (std::exp(1.0) * n), 1.0, 1e-3);
  EXPECT_LT(value, std::exp(1.0) * n);  // N (1 − 1/N)^−(N−1) increases towards e·N
}

TEST(Adra, AtThresholdOneItIsSlottedAloha) {
  for (int n : {1, 2, 3, 5, 7, 15}) {
    for (double p : {0.01, 0.1, 1.0 / n, 0.5, 0.9}) {
      EXPECT_NEAR(adra_success_probability(n, 1, p), std::pow(1.0 - p, n - 1), 1e-15);
      EXPECT_NEAR(adra_mean_aoi(n, 1, p) / slotted_aloha_mean_aoi(n, p), 1.0, 1e-14)
          << "N = " << n << ", p = " << p;
    }
  }
  EXPECT_EQ(adra_mean_aoi(3, 1, 1.0), std::numeric_limits<double>::infinity());
}

TEST(Adra, SuccessProbabilitySolvesItsFixedPointEquation) {
  for (int n : {2, 3, 5, 7, 10, 15}) {
    for (int delta : {1, 2, 3, n, 2 * n, 3 * n}) {
      for (double p : {0.02, 0.1, 0.3, 0.5, 0.8, 0.95, 1.0}) {
        const double q = adra_success_probability(n, delta, p);
        EXPECT_GE(q, 0.0);
        EXPECT_LE(q, 1.0);
        EXPECT_NEAR(adra_map(n, delta, p, q), q, 1e-12)
            << "N = " << n << ", delta = " << delta << ", p = " << p;
      }
    }
  }
  EXPECT_DOUBLE_EQ(adra_success_probability(1, 4, 0.7), 1.0);  // nobody to collide with
  EXPECT_THROW((void)adra_success_probability(3, 0, 0.5), std::invalid_argument);
  EXPECT_THROW((void)adra_success_probability(3, 2, 0.0), std::invalid_argument);
}

// g tangent to the diagonal: the iteration from q = 1 converges only like 1/k there.
// p = 1, N = 3, δ = 5: g(q) = (4q / (1 + 4q))², and q = g(q) ⟺ q (4q − 1)² = 0: a double
// root at 1/4. p = 1, N = 2, δ = 2: g(q) = q / (1 + q), the only root 0 is double.
TEST(Adra, FindsTheLargestRootAtATangency) {
  EXPECT_NEAR(adra_success_probability(3, 5, 1.0), 0.25, 1e-12);
  // A double root is fixed only to about √ε by floating point: g(q) − q = −q²/(1 + q) is
  // below 1e-16 for q < 1e-8. The fixed-point equation still holds to 1e-12.
  const double q_double = adra_success_probability(2, 2, 1.0);
  EXPECT_NEAR(q_double, 0.0, 1e-7);
  EXPECT_NEAR(adra_map(2, 2, 1.0, q_double), q_double, 1e-12);
  EXPECT_NEAR(adra_mean_aoi(3, 5, 1.0), 2.5 + 4.0 - 5.0 / (2.0 * (1.25 + 1.0 - 0.25)), 1e-9);
  // Close to the tangency the largest root is still found.
  for (double p : {0.999, 0.9999, 0.99999}) {
    const double q = adra_success_probability(3, 5, p);
    EXPECT_NEAR(adra_map(3, 5, p, q), q, 1e-12);
    EXPECT_GT(q, 0.2);
  }
}

TEST(Adra, TakesTheLargestOfThreeRoots) {
  // N = 5, δ = 15, p = 0.8: roots near 0.0024, 0.040 and 0.676 (sign changes of g(q) − q).
  const int n = 5;
  const int delta = 15;
  const double p = 0.8;
  std::vector<double> sign_changes;
  double previous = adra_map(n, delta, p, 0.0);
  for (int i = 1; i <= 100'000; ++i) {
    const double q = i / 100'000.0;
    const double h = adra_map(n, delta, p, q) - q;
    if ((h > 0.0) != (previous > 0.0)) sign_changes.push_back(q);
    previous = h;
  }
  ASSERT_EQ(sign_changes.size(), 3u);
  EXPECT_NEAR(adra_success_probability(n, delta, p), sign_changes.back(), 1e-5);
}

TEST(Adra, OptimumBeatsSlottedAlohaWithinTheThresholdCap) {
  for (int n : {3, 5, 7}) {
    const AdraOptimum best = adra_optimum(n);
    EXPECT_GE(best.delta, 1);
    EXPECT_LE(best.delta, 1.5 * n);
    EXPECT_GT(best.p, 0.0);
    EXPECT_LE(best.p, 1.0);
    EXPECT_DOUBLE_EQ(best.mean_aoi, adra_mean_aoi(n, best.delta, best.p));
    EXPECT_LT(best.mean_aoi, slotted_aloha_mean_aoi(n, slotted_aloha_optimal_p(n))) << "N = " << n;
  }
  const AdraOptimum single = adra_optimum(1);
  EXPECT_EQ(single.delta, 1);
  EXPECT_DOUBLE_EQ(single.p, 1.0);
  EXPECT_DOUBLE_EQ(single.mean_aoi, 1.0);
}

TEST(Adra, OptimumAgreesWithABruteForceGrid) {
  for (int n : {3, 5, 7}) {
    const AdraOptimum best = adra_optimum(n);
    const int max_delta = static_cast<int>(std::floor(1.5 * n));
    double grid_min = std::numeric_limits<double>::infinity();
    int grid_delta = 0;
    for (int delta = 1; delta <= max_delta; ++delta) {
      for (int k = 1; k <= 20'000; ++k) {
        const double value = adra_mean_aoi(n, delta, k / 20'000.0);
        if (value < grid_min) {
          grid_min = value;
          grid_delta = delta;
        }
      }
    }
    EXPECT_EQ(best.delta, grid_delta) << "N = " << n;
    EXPECT_LE(best.mean_aoi, grid_min * (1.0 + 1e-12)) << "N = " << n;  // never worse
    EXPECT_NEAR(best.mean_aoi / grid_min, 1.0, 1e-6) << "N = " << n;
  }
}

TEST(Adra, UnconstrainedOptimumIsInTheJammingRegime) {
  // Without the cap the formula prefers p close to 1 and δ beyond 2 N — settings that jam in
  // simulation (UnconstrainedOptimumJamsInMonteCarlo below; protocol-notes.md).
  for (int n : {3, 5, 7}) {
    const AdraOptimum free = adra_optimum(n, 4.0);
    EXPECT_GE(free.delta, 2 * n) << "N = " << n;
    EXPECT_GT(free.p, 0.9) << "N = " << n;
    EXPECT_LT(free.mean_aoi, adra_optimum(n).mean_aoi);
  }
}

TEST(SlottedAloha, FormulaMatchesMonteCarloWithinFiveStandardErrors) {
  const int n = 5;
  for (double p : {0.2, 0.35}) {
    const MonteCarloEstimate mc = simulate_threshold_aloha(n, 1, p, 2'000'000, 20261214);
    const double formula = slotted_aloha_mean_aoi(n, p);
    EXPECT_NEAR(mc.mean, formula, 5.0 * mc.standard_error)
        << "p = " << p << ": MC " << mc.mean << " ± " << mc.standard_error;
    RecordProperty("sa_p" + std::to_string(p), std::to_string(mc.mean / formula - 1.0));
  }
}

// The ADRA formula rests on two approximations: successive attempts of a node succeed
// independently with one probability q (renewal), and q comes from treating the other nodes
// as independent (mean field). The same idealised model run by Monte Carlo shows where they
// hold. Observed (seed below, 2e6 slots, SE 0.1–0.3 % of the mean):
//  - small p (p ≤ 0.3 at N = 5, i.e. ≲ 1.5/N): within 0.7 % — the tolerance here is 1.5 %;
//  - large p (p ≈ 0.4–0.5 at N = 5, which includes the formula's own constrained optimum):
//    the formula underestimates by 8–10 %. Collisions are sticky: the nodes that collided stay
//    active together, so failures come in bursts, inter-delivery times are more variable than
//    geometric, and the mean AoI is larger (the renewal part; the MC's own per-attempt
//    success rate plugged into the formula leaves most of the gap). The check is 3 %–15 %
//    above the formula: the formula errs low there and is no estimate to within 3 %.
//  - at N = 10's optimum (δ = 15, p ≈ 0.22) the gap is +6.1 % (checked below 10 %); at the
//    optimum it shrinks slowly with N (+3.7 % at N = 15, table in docs/theory.md).
TEST(Adra, FormulaMatchesMonteCarloWhereItsApproximationsHold) {
  struct Point {
    int n;
    int delta;
    double p;
    double min_gap;
    double max_gap;
  };
  const AdraOptimum best5 = adra_optimum(5);
  const AdraOptimum best10 = adra_optimum(10);
  const std::vector<Point> points = {
      {5, 2, 0.3, -0.015, 0.015},          {5, 3, 0.3, -0.015, 0.015},
      {5, 4, 0.2, -0.015, 0.015},          {5, 7, 0.2, -0.015, 0.015},
      {5, 5, 0.5, 0.03, 0.15},             {5, best5.delta, best5.p, 0.03, 0.15},
      {10, best10.delta, best10.p, 0.0, 0.10},
  };
  for (const Point& point : points) {
    const MonteCarloEstimate mc =
        simulate_threshold_aloha(point.n, point.delta, point.p, 2'000'000, 20261214);
    const double formula = adra_mean_aoi(point.n, point.delta, point.p);
    const double gap = mc.mean / formula - 1.0;
    std::printf("ADRA N=%d delta=%d p=%.4f: formula %.4f, MC %.4f +- %.4f (gap %+.2f%%)\n",
                point.n, point.delta, point.p, formula, mc.mean, mc.standard_error, 100.0 * gap);
    EXPECT_GE(gap, point.min_gap) << "N = " << point.n << ", delta = " << point.delta
                                  << ", p = " << point.p;
    EXPECT_LE(gap, point.max_gap) << "N = " << point.n << ", delta = " << point.delta
                                  << ", p = " << point.p;
  }
}

// The unconstrained optimum for N = 5 (δ = 11, p ≈ 1) promises a mean AoI below 7, but with
// p slightly below 1 two nodes soon become active together and then collide in nearly every
// slot while the rest cross the threshold too: the network jams and the AoI grows without
// bound. (At p = 1 exactly, staggered ages give collision-free TDMA: a knife edge.)
TEST(Adra, UnconstrainedOptimumJamsInMonteCarlo) {
  const int n = 5;
  const AdraOptimum free = adra_optimum(n, 4.0);
  const MonteCarloEstimate mc = simulate_threshold_aloha(n, free.delta, 0.95, 200'000, 20261214);
  EXPECT_GT(mc.mean, 100.0 * adra_mean_aoi(n, free.delta, 0.95));
}

// Prints docs/theory.md's table: the constrained optimum, its formula and Monte-Carlo mean AoI,
// SA at p = 1/N, and the optimum with δ up to 4 N (unconstrained in effect).
TEST(DISABLED_Adra, PrintAdraOptimumTable) {
  std::printf("| N | δ* | p* | ADRA formula | ADRA MC | SA (p = 1/N) | free δ | free p | free formula |\n");
  std::printf("|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (int n = 2; n <= 15; ++n) {
    const AdraOptimum best = adra_optimum(n);
    const AdraOptimum free = adra_optimum(n, 4.0);
    const MonteCarloEstimate mc =
        simulate_threshold_aloha(n, best.delta, best.p, 2'000'000, 20261214);
    std::printf("| %d | %d | %.4f | %.3f | %.3f | %.3f | %d (%.2f N) | %.3f | %.3f |\n", n,
                best.delta, best.p, best.mean_aoi, mc.mean,
                slotted_aloha_mean_aoi(n, slotted_aloha_optimal_p(n)), free.delta,
                free.delta / static_cast<double>(n), free.p, free.mean_aoi);
  }
}

TEST(PureAloha, SuccessProbabilityAndThroughput) {
  EXPECT_DOUBLE_EQ(pure_aloha_success_probability(0.0), 1.0);
  EXPECT_DOUBLE_EQ(pure_aloha_success_probability(0.5), std::exp(-1.0));
  EXPECT_DOUBLE_EQ(pure_aloha_throughput(0.5), 0.5 / std::exp(1.0));  // the classic 18.4 %
  EXPECT_DOUBLE_EQ(pure_aloha_throughput(0.0), 0.0);
  for (int k = 0; k <= 1000; ++k) {
    EXPECT_LE(pure_aloha_throughput(k / 200.0), pure_aloha_throughput(0.5));
  }
  EXPECT_THROW((void)pure_aloha_success_probability(-0.1), std::invalid_argument);
}

// For r = 1 the series has one term, T(h+1) = f(h+1), so W(h) = h f(h+1) − S(h); for
// f(h) = h that is h(h+1) − h(h+1)/2 = h(h+1)/2.
TEST(WhittleIndex, ReducesToHalfHTimesHPlusOneForLinearPenaltyAndPerfectLinks) {
  const auto linear = [](long h) { return static_cast<double>(h); };
  for (long h : {1L, 2L, 3L, 10L, 100L}) {
    EXPECT_DOUBLE_EQ(whittle_index(h, 1.0, linear), static_cast<double>(h * (h + 1)) / 2.0);
  }
}

// For f(h) = h and r < 1: T(h+1) = (h+1)/r + (1−r)/r², so
// W(h) = r h (h+1)/2 + (1 − r) h = (r h / 2) (h + (2 − r)/r), Kadota et al.'s index.
TEST(WhittleIndex, MatchesADirectTruncatedSumAndKadotasClosedForm) {
  const auto linear = [](long h) { return static_cast<double>(h); };
  const auto quadratic = [](long h) { return static_cast<double>(h) * static_cast<double>(h); };
  const auto direct = [](long h, double r, const auto& f) {
    double s = 0.0;
    for (long k = 1; k <= h; ++k) s += f(k);
    double t = 0.0;
    for (long j = 0; j < 20'000; ++j) t += std::pow(1.0 - r, static_cast<double>(j)) * f(h + 1 + j);
    return r * (r * static_cast<double>(h) * t - s);
  };
  for (double r : {0.05, 0.3, 0.7, 0.99}) {
    for (long h : {1L, 2L, 5L, 20L}) {
      const double w = whittle_index(h, r, linear);
      const double hd = static_cast<double>(h);
      EXPECT_NEAR(w / (r * hd / 2.0 * (hd + (2.0 - r) / r)), 1.0, 1e-12) << "r=" << r << " h=" << h;
      EXPECT_NEAR(w / direct(h, r, linear), 1.0, 1e-11) << "r=" << r << " h=" << h;
      EXPECT_NEAR(whittle_index(h, r, quadratic) / direct(h, r, quadratic), 1.0, 1e-11)
          << "r=" << r << " h=" << h;
    }
  }
}

// f(h) = 2^h: S(h) = 2^(h+1) − 2 and T(h+1) = 2^(h+1) / (1 − 2(1 − r)) for 2(1 − r) < 1.
TEST(WhittleIndex, GeometricPenaltyConvergesOnlyWhenOneMinusRTimesGrowthIsBelowOne) {
  const auto doubling = [](long h) { return std::ldexp(1.0, static_cast<int>(h)); };
  for (double r : {0.6, 0.9}) {
    for (long h : {1L, 4L, 10L}) {
      const double two_h1 = std::ldexp(1.0, static_cast<int>(h + 1));
      const double expected =
          r * (r * static_cast<double>(h) * two_h1 / (1.0 - 2.0 * (1.0 - r)) - (two_h1 - 2.0));
      EXPECT_NEAR(whittle_index(h, r, doubling) / expected, 1.0, 1e-12);
    }
  }
  EXPECT_THROW((void)whittle_index(3, 0.5, doubling), std::domain_error);  // (1 − r)·2 = 1
  EXPECT_THROW((void)whittle_index(3, 0.2, doubling), std::domain_error);  // 1.6 > 1
  EXPECT_THROW((void)whittle_index(0, 0.5, doubling), std::invalid_argument);
  EXPECT_THROW((void)whittle_index(3, 0.0, doubling), std::invalid_argument);
}

}  // namespace
}  // namespace ncsmac::theory
