// scheduling_lower_bound against what schedules can reach: exactly round robin's cost for
// identical loops (where the relaxation is tight), and never above the best periodic schedule
// (exhaustive search) or the optimal policy (relative value iteration of the exact average-cost
// problem) for small N, with reliable and unreliable links.
//
// The metric is the MSE of a scalar loop x[t+1] = a x[t] + w, w ~ N(0, 1), after Δ steps
// without an update: f(Δ) = Σ_{j<Δ} a^{2j} (paper eq. MSEage with Σ_w = 1).
#include "ncsmac/theory/scheduling_bound.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

namespace ncsmac::theory {
namespace {

std::vector<double> scalar_mse(double a, std::size_t ages) {
  std::vector<double> f;
  double sum = 0.0;
  double power = 1.0;
  for (std::size_t age = 1; age <= ages; ++age) {
    sum += power;
    power *= a * a;
    f.push_back(sum);
  }
  return f;
}

BoundLoop loop(double a, std::size_t ages, double q = 1.0) {
  return BoundLoop{scalar_mse(a, ages), q};
}

// The metric at age Δ ≥ 1, constant beyond the table (as the bound extends it).
double metric(const BoundLoop& l, std::size_t age) {
  return l.metric_by_age[std::min(age, l.metric_by_age.size()) - 1];
}

// Identical loops served in turn: each sees ages 1..N, so the mean is S(N)/N; no schedule does
// better (by symmetry and convexity), and the bound reaches it.
TEST(SchedulingBound, EqualsRoundRobinForIdenticalReliableLoops) {
  for (const double a : {0.8, 1.2}) {
    for (std::size_t n = 1; n <= 8; ++n) {
      const std::vector<BoundLoop> loops(n, loop(a, 200));
      double cumulative = 0.0;
      for (std::size_t age = 1; age <= n; ++age) cumulative += metric(loops[0], age);
      const SchedulingBound bound = scheduling_lower_bound(loops);
      EXPECT_NEAR(bound.value, cumulative / static_cast<double>(n), 1e-9 * cumulative)
          << "a = " << a << ", N = " << n;
      EXPECT_NEAR(bound.attempts_per_slot, 1.0, 1e-9);
      for (const double rate : bound.delivery_rates) {
        EXPECT_NEAR(rate, 1.0 / static_cast<double>(n), 1e-12);
      }
    }
  }
}

// The mean per-slot metric of the periodic schedule `sequence` (loop indices), reliable links:
// a loop served at positions with cyclic gaps g_j pays Σ_j S(g_j) per period; a loop never
// served pays its table's last value (the bound's extension) in every slot.
double periodic_cost(const std::vector<BoundLoop>& loops, const std::vector<std::size_t>& sequence) {
  const std::size_t period = sequence.size();
  double total = 0.0;
  for (std::size_t i = 0; i < loops.size(); ++i) {
    std::vector<std::size_t> positions;
    for (std::size_t t = 0; t < period; ++t) {
      if (sequence[t] == i) positions.push_back(t);
    }
    if (positions.empty()) {
      total += metric(loops[i], 1'000'000);
      continue;
    }
    double per_period = 0.0;
    for (std::size_t j = 0; j < positions.size(); ++j) {
      const std::size_t next = j + 1 < positions.size() ? positions[j + 1] : positions[0] + period;
      for (std::size_t age = 1; age <= next - positions[j]; ++age) per_period += metric(loops[i], age);
    }
    total += per_period / static_cast<double>(period);
  }
  return total / static_cast<double>(loops.size());
}

double best_periodic_cost(const std::vector<BoundLoop>& loops, std::size_t longest_period) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t period = 1; period <= longest_period; ++period) {
    std::vector<std::size_t> sequence(period, 0);
    while (true) {
      best = std::min(best, periodic_cost(loops, sequence));
      std::size_t k = 0;
      while (k < period && ++sequence[k] == loops.size()) sequence[k++] = 0;
      if (k == period) break;
    }
  }
  return best;
}

// The optimal long-run mean per-slot metric of the exact problem: each slot the scheduler picks
// one loop, whose attempt succeeds with probability q (its age is then 1 in the next slot);
// every other age grows by one. Ages are capped at the tables' length M, beyond which the
// metric is constant (the bound's extension), so the capped chain is the exact problem.
// Relative value iteration on the aperiodic transform (stay put with probability 1/2).
double optimal_cost(const std::vector<BoundLoop>& loops, std::size_t cap) {
  const std::size_t n = loops.size();
  std::size_t states = 1;
  for (std::size_t i = 0; i < n; ++i) states *= cap;
  std::vector<std::vector<std::size_t>> ages(states, std::vector<std::size_t>(n));
  std::vector<double> cost(states, 0.0);
  for (std::size_t s = 0; s < states; ++s) {
    std::size_t rest = s;
    for (std::size_t i = 0; i < n; ++i) {
      ages[s][i] = rest % cap + 1;
      rest /= cap;
      cost[s] += metric(loops[i], ages[s][i]) / static_cast<double>(n);
    }
  }
  const auto index = [&](const std::vector<std::size_t>& a) {
    std::size_t s = 0;
    for (std::size_t i = n; i-- > 0;) s = s * cap + (a[i] - 1);
    return s;
  };
  // Successor of state s when loop `chosen` is served: delivered or not.
  std::vector<std::vector<std::size_t>> delivered(states, std::vector<std::size_t>(n));
  std::vector<std::vector<std::size_t>> missed(states, std::vector<std::size_t>(n));
  for (std::size_t s = 0; s < states; ++s) {
    for (std::size_t chosen = 0; chosen < n; ++chosen) {
      std::vector<std::size_t> next(n);
      for (std::size_t i = 0; i < n; ++i) next[i] = std::min(ages[s][i] + 1, cap);
      missed[s][chosen] = index(next);
      next[chosen] = 1;
      delivered[s][chosen] = index(next);
    }
  }
  std::vector<double> value(states, 0.0);
  std::vector<double> updated(states);
  double gain = 0.0;
  for (int iteration = 0; iteration < 100'000; ++iteration) {
    for (std::size_t s = 0; s < states; ++s) {
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t chosen = 0; chosen < n; ++chosen) {
        const double q = loops[chosen].success_probability;
        best = std::min(best, q * value[delivered[s][chosen]] + (1 - q) * value[missed[s][chosen]]);
      }
      updated[s] = 0.5 * value[s] + 0.5 * (cost[s] + best);
    }
    double low = std::numeric_limits<double>::infinity();
    double high = -low;
    for (std::size_t s = 0; s < states; ++s) {
      low = std::min(low, updated[s] - value[s]);
      high = std::max(high, updated[s] - value[s]);
    }
    const double reference = updated[0];
    for (std::size_t s = 0; s < states; ++s) value[s] = updated[s] - reference;
    gain = 0.5 * (low + high);
    if (high - low < 1e-11 * std::max(1.0, std::abs(gain))) break;
  }
  return 2.0 * gain;  // the transform halves the gain
}

// Heterogeneous loops, reliable links: bound ≤ optimum ≤ best periodic schedule of period ≤ 8,
// and the relaxation stays within 10 % of the optimum here (measured: printed).
TEST(SchedulingBound, NeverAboveTheOptimumOrTheBestPeriodicSchedule) {
  const std::size_t cap = 12;
  const std::vector<std::vector<BoundLoop>> networks = {
      {loop(0.8, cap), loop(1.2, cap)},
      {loop(0.9, cap), loop(1.1, cap), loop(1.3, cap)},
      {loop(0.5, cap), loop(0.5, cap), loop(1.25, cap)},
  };
  for (const auto& loops : networks) {
    const double bound = scheduling_lower_bound(loops).value;
    const double optimum = optimal_cost(loops, cap);
    const double periodic = best_periodic_cost(loops, 8);
    std::printf("N=%zu: bound %.6f, optimum %.6f, best periodic %.6f, bound/optimum %.4f\n",
                loops.size(), bound, optimum, periodic, bound / optimum);
    EXPECT_LE(bound, optimum * (1 + 1e-9));
    EXPECT_LE(optimum, periodic * (1 + 1e-9));
    EXPECT_GT(bound, 0.9 * optimum);
  }
}

// Unreliable links: the budget counts attempts (rate / q); still below the optimum.
TEST(SchedulingBound, CountsAttemptsOnUnreliableLinks) {
  const std::size_t cap = 12;
  const std::vector<BoundLoop> loops = {loop(0.9, cap, 0.6), loop(1.2, cap, 0.9),
                                        loop(1.1, cap, 0.75)};
  const SchedulingBound bound = scheduling_lower_bound(loops);
  const double optimum = optimal_cost(loops, cap);
  std::printf("unreliable N=3: bound %.6f, optimum %.6f, bound/optimum %.4f\n", bound.value,
              optimum, bound.value / optimum);
  EXPECT_LE(bound.value, optimum * (1 + 1e-9));
  EXPECT_GT(bound.value, 0.8 * optimum);
  for (std::size_t i = 0; i < loops.size(); ++i) {
    EXPECT_LE(bound.delivery_rates[i], loops[i].success_probability + 1e-12);
  }
  // The same loops on perfect links can only be cheaper.
  std::vector<BoundLoop> reliable = loops;
  for (BoundLoop& l : reliable) l.success_probability = 1.0;
  EXPECT_LT(scheduling_lower_bound(reliable).value, bound.value);
}

// c attempts per slot: N identical loops share c per slot, each served every N/c slots when
// that is whole (the relaxation is then exact), and never more than once per slot.
TEST(SchedulingBound, MoreAttemptsPerSlotServeEachLoopMoreOften) {
  const std::vector<BoundLoop> loops(4, loop(1.2, 100));
  const auto mean_of_first = [&](std::size_t k) {
    double sum = 0.0;
    for (std::size_t age = 1; age <= k; ++age) sum += metric(loops[0], age);
    return sum / static_cast<double>(k);
  };
  EXPECT_NEAR(scheduling_lower_bound(loops, 2.0).value, mean_of_first(2), 1e-9);
  EXPECT_NEAR(scheduling_lower_bound(loops, 4.0).value, mean_of_first(1), 1e-12);
  EXPECT_NEAR(scheduling_lower_bound(loops, 9.0).value, mean_of_first(1), 1e-12);
  EXPECT_LT(scheduling_lower_bound(loops, 1.5).value, scheduling_lower_bound(loops, 1.0).value);
  EXPECT_THROW(scheduling_lower_bound(loops, 0.0), std::invalid_argument);
}

// Every price gives a valid bound, so a shorter table (ages beyond it priced at its last
// value, lower than the truth for a growing metric) gives a lower or equal bound.
// Per-loop periods: a loop of period ρ slots served x times per own step takes x / ρ
// deliveries per slot. N identical loops at ρ = 2 served in turn are each served every N slots,
// N / 2 of their own steps, so with N / 2 = k whole the bound is RR's S(k) / k (tight, as for
// ρ = 1), the same as for loops at ρ = 1 with 2 deliveries per slot.
TEST(SchedulingBound, CountsALoopOfLongerPeriodInItsOwnSteps) {
  for (const std::size_t n : {2, 4, 6, 8}) {
    std::vector<BoundLoop> loops(n, loop(1.2, 200));
    for (BoundLoop& l : loops) l.period_in_slots = 2.0;
    const std::size_t k = n / 2;
    double cumulative = 0.0;
    for (std::size_t age = 1; age <= k; ++age) cumulative += metric(loops[0], age);
    const SchedulingBound bound = scheduling_lower_bound(loops);
    EXPECT_NEAR(bound.value, cumulative / static_cast<double>(k), 1e-9 * cumulative) << n;
    EXPECT_NEAR(bound.attempts_per_slot, 1.0, 1e-9);
    for (const double rate : bound.delivery_rates) {
      EXPECT_NEAR(rate, 1.0 / static_cast<double>(k), 1e-12);
    }
    std::vector<BoundLoop> one_slot(n, loop(1.2, 200));
    EXPECT_NEAR(scheduling_lower_bound(one_slot, 2.0).value, bound.value, 1e-9 * bound.value);
  }
}

// One loop at ρ = 1 and two at ρ = 2, metric f(Δ) = Δ (the AoI): h(x) = (1/x + 1) / 2 at
// x = 1/k, affine between. The schedule A B1 A B2 serves A every 2 slots and each B every 4
// slots = 2 of its steps: every mean age is 1.5. No rate change helps: h falls by 1 per unit
// of x above x = 1/2 and by 3 below it, and a unit of x costs A one unit of the slot budget and
// a B half a unit, so moving budget from A to a B gains 2 and costs 3 per unit, the other way
// gains 1 and costs 6. The relaxation's optimum, and the bound, is 1.5.
TEST(SchedulingBound, MixedPeriodsMeetTheClosedForm) {
  std::vector<double> age(50);
  for (std::size_t k = 0; k < age.size(); ++k) age[k] = static_cast<double>(k + 1);
  std::vector<BoundLoop> loops = {BoundLoop{age, 1.0, 1.0}, BoundLoop{age, 1.0, 2.0},
                                  BoundLoop{age, 1.0, 2.0}};
  const SchedulingBound bound = scheduling_lower_bound(loops);
  EXPECT_NEAR(bound.value, 1.5, 1e-9);
  EXPECT_NEAR(bound.delivery_rates[0], 0.5, 1e-9);
  EXPECT_NEAR(bound.delivery_rates[1], 0.5, 1e-9);
  EXPECT_NEAR(bound.delivery_rates[2], 0.5, 1e-9);
  EXPECT_NEAR(bound.attempts_per_slot, 1.0, 1e-9);
  // The same loops all sampling every slot are dearer: each served every 3 slots, S(3)/3 = 2.
  const std::vector<BoundLoop> one_period(3, BoundLoop{age, 1.0, 1.0});
  EXPECT_NEAR(scheduling_lower_bound(one_period).value, 2.0, 1e-9);
}

TEST(SchedulingBound, RejectsABadPeriod) {
  for (const double rho : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(),
                           std::numeric_limits<double>::infinity()}) {
    EXPECT_THROW(scheduling_lower_bound(std::vector<BoundLoop>{BoundLoop{{1.0}, 1.0, rho}}),
                 std::invalid_argument)
        << rho;
  }
}

TEST(SchedulingBound, AShorterTableGivesALowerBound) {
  std::vector<BoundLoop> full;
  std::vector<BoundLoop> short_tables;
  for (const double a : {0.7, 0.95, 1.05, 1.15}) {
    full.push_back(loop(a, 400));
    short_tables.push_back(loop(a, 4));
  }
  EXPECT_LE(scheduling_lower_bound(short_tables).value, scheduling_lower_bound(full).value);
  EXPECT_GT(scheduling_lower_bound(short_tables).value, 0.0);
}

// Many loops, one of them never worth serving within its table: the bound stays finite and its
// rates respect the budget.
TEST(SchedulingBound, ScalesToManyLoops) {
  std::vector<BoundLoop> loops;
  for (std::size_t i = 0; i < 1000; ++i) loops.push_back(loop(0.5 + 0.6 * double(i % 7) / 6, 1000));
  const SchedulingBound bound = scheduling_lower_bound(loops);
  EXPECT_TRUE(std::isfinite(bound.value));
  EXPECT_NEAR(bound.attempts_per_slot, 1.0, 0.01);
}

// h(x) = x S̃(1/x) of docs/bound.md step 1, S̃ the linear interpolation of S(k) = f(1) + … +
// f(k), the table extended at its last value; h(0) is the table's last value.
double relaxed_cost(const BoundLoop& l, double rate) {
  if (rate == 0.0) return l.metric_by_age.back();
  const double gap = 1.0 / rate;
  const auto whole = static_cast<std::size_t>(std::floor(gap + 1e-12));
  double cumulative = 0.0;
  for (std::size_t age = 1; age <= whole; ++age) cumulative += metric(l, age);
  return rate * (cumulative + std::max(0.0, gap - static_cast<double>(whole)) * metric(l, whole + 1));
}

// The rates solve the relaxation: they fill the budget, respect each loop's limit, and their
// relaxed cost (1/N) Σ h_i(x_i) equals the dual value (strong duality), which is what the
// bound-rate policy (mac/bound_rate_policy.hpp) relies on. Checked on reliable and lossy
// networks where the price falls between two whole gaps of some loop, so the rates are mixed.
TEST(SchedulingBound, RatesAttainTheBoundInTheRelaxation) {
  const std::vector<std::vector<BoundLoop>> networks = {
      {loop(1.0, 400), loop(1.1, 400), loop(1.2, 400), loop(1.0, 400), loop(1.1, 400)},
      {loop(0.9, 400), loop(1.1, 400), loop(1.3, 400)},
      {loop(0.9, 400, 0.6), loop(1.2, 400, 0.9), loop(1.1, 400, 0.75)},
  };
  for (const auto& loops : networks) {
    const SchedulingBound bound = scheduling_lower_bound(loops);
    double attempts = 0.0;
    double cost = 0.0;
    for (std::size_t i = 0; i < loops.size(); ++i) {
      const double x = bound.delivery_rates[i];
      EXPECT_GE(x, 0.0);
      EXPECT_LE(x, std::min(1.0, loops[i].success_probability) + 1e-12);
      attempts += x / loops[i].success_probability;
      cost += relaxed_cost(loops[i], x);
    }
    cost /= static_cast<double>(loops.size());
    EXPECT_NEAR(attempts, 1.0, 1e-9);
    EXPECT_NEAR(bound.attempts_per_slot, attempts, 1e-12);
    // The bisection stops within 1e-15 of the price; the value is then exact to ~1e-12.
    EXPECT_NEAR(cost / bound.value, 1.0, 1e-9) << loops.size();
  }
}

// The rates with per-loop periods are attainable, but only by ages counted from each loop's
// sampling instants. Slot model: ten loops, every other one sampled every ρ = 4 slots (the
// paper's mid loop held at 10 ms and at 40 ms: a = 1.1 and 1.1⁴, Σ = 1 per own step), phases
// aligned. Served in slot t, a loop delivers the sample of its own step k = ⌊t/ρ⌋, which sets its
// age to 1 from own step k + 1; it pays f(age) in every slot (its mean per own step). Each
// slot goes to the largest x_i · Δ_i (earliest deadline first on the relaxed periods 1/x_i,
// as mac/bound_rate_policy.hpp ranks), ties to the lowest loop, where Δ_i is either
//   - the true age as the scheduler would see it after this slot's delivery (own step − k), or
//   - a gateway's count from the arrival, 1 + ⌊(t − arrival)/ρ⌋ (mac/gateway_age_tracker.hpp,
//     which does not know the sampling instants).
// With the bound's rates for these periods and true ages the schedule pays the bound (to the
// edge of a 100 000-slot window); with the gateway's count it pays 7.8 % more (6.7235 against
// 6.2358), and rates made as if every ρ were 1 pay 2.6 % more (6.3972). The simulator on the
// ideal preset gave 1.078 and 1.025 for the two rankings on the gateway's count
// (docs/beyond.md), as this model does.
double edf_slot_cost(const std::vector<BoundLoop>& loops, const std::vector<long>& periods,
                     const std::vector<double>& rates, bool true_ages) {
  const std::size_t n = loops.size();
  std::vector<long> served(n, -1), previous(n, -1), arrival(n, 0);
  const long slots = 120'000, warmup = 20'000;
  double total = 0.0;
  for (long t = 0; t < slots; ++t) {
    std::size_t best = 0;
    double best_score = -1.0;
    for (std::size_t i = 0; i < n; ++i) {
      const long age = true_ages ? t / periods[i] - served[i] : 1 + (t - arrival[i]) / periods[i];
      const double score = rates[i] * static_cast<double>(age);
      if (score > best_score) {
        best_score = score;
        best = i;
      }
    }
    if (t >= warmup) {
      for (std::size_t i = 0; i < n; ++i) {
        const long own = t / periods[i];
        const long held = served[i] < own ? served[i] : previous[i];  // delivered before `own`
        total += metric(loops[i], static_cast<std::size_t>(own - held));
      }
    }
    const long own = t / periods[best];
    if (served[best] != own) {
      previous[best] = served[best];
      served[best] = own;
    }
    arrival[best] = t + 1;
  }
  return total / static_cast<double>(slots - warmup) / static_cast<double>(n);
}

TEST(SchedulingBound, PerLoopPeriodRatesAreMetOnlyByAgesFromTheSamplingInstants) {
  std::vector<BoundLoop> loops, as_if_one_period;
  std::vector<long> periods;
  for (std::size_t i = 0; i < 10; ++i) {
    const long rho = i % 2 == 0 ? 1 : 4;
    BoundLoop l = loop(std::pow(1.1, static_cast<double>(rho)), 2000);
    as_if_one_period.push_back(l);
    l.period_in_slots = static_cast<double>(rho);
    loops.push_back(l);
    periods.push_back(rho);
  }
  const SchedulingBound bound = scheduling_lower_bound(loops);
  const std::vector<double> blind = scheduling_lower_bound(as_if_one_period).delivery_rates;
  const double exact = edf_slot_cost(loops, periods, bound.delivery_rates, true);
  const double counted = edf_slot_cost(loops, periods, bound.delivery_rates, false);
  const double blind_counted = edf_slot_cost(loops, periods, blind, false);
  EXPECT_NEAR(exact / bound.value, 1.0, 1e-4);  // the window's edge: a frame in 100 000 slots
  EXPECT_GT(counted / bound.value, 1.05);
  EXPECT_GT(blind_counted / bound.value, 1.02);
  EXPECT_LT(blind_counted, counted);
}

// An entry with copies = k is k identical loops: the same value, and the rate each of the k
// loops gets.
TEST(SchedulingBound, CopiesStandForIdenticalLoops) {
  std::vector<BoundLoop> expanded;
  std::vector<BoundLoop> grouped;
  for (const auto& [a, k] : {std::pair{1.0, 5u}, std::pair{1.1, 5u}, std::pair{1.2, 5u}}) {
    for (std::size_t j = 0; j < k; ++j) expanded.push_back(loop(a, 600, 0.8));
    grouped.push_back(loop(a, 600, 0.8));
    grouped.back().copies = k;
  }
  const SchedulingBound full = scheduling_lower_bound(expanded);
  const SchedulingBound compact = scheduling_lower_bound(grouped);
  EXPECT_NEAR(compact.value / full.value, 1.0, 1e-12);
  EXPECT_NEAR(compact.attempts_per_slot, full.attempts_per_slot, 1e-12);
  ASSERT_EQ(compact.delivery_rates.size(), 3u);
  for (std::size_t g = 0; g < 3; ++g) {
    EXPECT_NEAR(compact.delivery_rates[g], full.delivery_rates[5 * g], 1e-12) << g;
  }
  BoundLoop none = loop(1.0, 3);
  none.copies = 0;
  EXPECT_THROW(scheduling_lower_bound(std::vector<BoundLoop>{none}), std::invalid_argument);
}

TEST(SchedulingBound, RejectsBadTables) {
  EXPECT_THROW(scheduling_lower_bound(std::vector<BoundLoop>{}), std::invalid_argument);
  EXPECT_THROW(scheduling_lower_bound(std::vector<BoundLoop>{BoundLoop{{}, 1.0}}),
               std::invalid_argument);
  EXPECT_THROW(scheduling_lower_bound(std::vector<BoundLoop>{BoundLoop{{1.0, 0.5}, 1.0}}),
               std::invalid_argument);  // decreasing
  EXPECT_THROW(scheduling_lower_bound(std::vector<BoundLoop>{BoundLoop{{1.0, NAN}, 1.0}}),
               std::invalid_argument);
  EXPECT_THROW(scheduling_lower_bound(std::vector<BoundLoop>{BoundLoop{{1.0}, 0.0}}),
               std::invalid_argument);
  EXPECT_THROW(scheduling_lower_bound(std::vector<BoundLoop>{BoundLoop{{1.0}, 1.5}}),
               std::invalid_argument);
  try {
    scheduling_lower_bound(std::vector<BoundLoop>{loop(1.0, 3), BoundLoop{{1.0, 2.0, 1.5}, 1.0}});
    FAIL() << "no error";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("loop 2: metric at age 3"), std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace ncsmac::theory
