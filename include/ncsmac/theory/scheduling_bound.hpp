// A lower bound on the network-mean metric that no schedule with at most one transmission per
// slot can beat (docs/bound.md has the derivation). Each loop i pays f_i(Δ) in a slot in which
// its age is Δ (1 in the slot after a delivery, paper section "Age of Information"), for
// instance MSE(Δ) of the paper's eq. MSEage; its deliveries succeed with probability q_i per
// attempt.
//
// Relaxation: served with long-run delivery rate x_i per own step, loop i pays at least
// h_i(x_i) = x_i · S̃_i(1/x_i) per own step, S̃_i the linear interpolation of the cumulative
// metric S_i(k) = f_i(1) + … + f_i(k) (convex for a nondecreasing f_i; Jensen over the gaps
// between deliveries), and the attempts obey Σ_i x_i / (q_i ρ_i) ≤ 1 per slot (ρ_i its period
// in slots, 1 in the paper). The bound is the Lagrange dual of that budget,
//   max over p ≥ 0 of (1/N) (Σ_i min over x_i of [h_i(x_i) + p x_i / (q_i ρ_i)] − p),
// h_i piecewise affine in x_i with breaks at 1/k, so each inner minimum lies at some x_i = 1/k
// (or at x_i = 0, or x_i = q_i ρ_i when that is below 1). Every p gives a valid bound; the value returned is
// the dual at the best p found, never a primal value at rounded rates.
//
// A table that ends at age K (f_i known for Δ = 1..K) is extended as if f_i stayed at f_i(K)
// beyond it, which keeps the bound valid for a nondecreasing f_i; a longer table makes it
// tighter where long gaps pay.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace ncsmac::theory {

struct BoundLoop {
  // f(1), f(2), …, f(K): the expected metric in a slot at age Δ = 1..K; K ≥ 1, every entry
  // finite, ≥ 0 and nondecreasing in Δ. (A table of a diverging metric stops before it
  // overflows; the bound then treats ages beyond K as costing f(K), still a lower bound.)
  std::vector<double> metric_by_age;
  // q, the probability that an attempt delivers, in (0, 1].
  double success_probability = 1.0;
  // ρ = T_i / slot: the loop's own sampling period in slots, > 0 (1: one step per slot). Its
  // metric table, its rate x and its share of the network mean are in its own steps; a loop
  // served x times per own step uses x / ρ deliveries (x / (q ρ) attempts) per slot.
  double period_in_slots = 1.0;
  // How many identical loops this entry stands for (≥ 1): they count `copies` times in the
  // mean and in the budget and share one rate, so a network of a few loop classes needs one
  // table per class (mac/bound_rate_policy.hpp).
  std::size_t copies = 1;
};

struct SchedulingBound {
  double value = 0.0;       // the lower bound on the mean over loops of the per-slot metric
  double price = 0.0;       // the multiplier p of the attempt budget where it was attained
  // Each loop's delivery rate x_i (0: never served; one per entry of `loops`) and the attempts
  // Σ x_i / q_i they ask for. They solve the relaxation (its primal): the minimising rates at
  // the two ends of the price interval, mixed so that the attempts fill the budget when it
  // binds, so (1/N) Σ_i h_i(x_i) equals `value` (strong duality; tests/theory checks it). A
  // schedule that serves loop i at gaps alternating between ⌊1/x_i⌋ and ⌈1/x_i⌉ would pay
  // exactly the bound, if the gaps of all loops fitted together (mac/bound_rate_policy.hpp).
  std::vector<double> delivery_rates;
  double attempts_per_slot = 0.0;
};

// The bound for `loops` (at least one) when the channel fits `attempts_per_slot` attempts in a
// slot (1 for a beacon schedule and for polling where a poll and its answer fill a slot; about
// T_s / round trip for polling with shorter frames); a loop is delivered at most once per slot
// (its age cannot fall below 1). std::invalid_argument naming the loop (1-based) and the age for
// a table that is empty, not finite, negative or decreasing, a success probability outside
// (0, 1], a period_in_slots not positive and finite, copies of 0, or attempts_per_slot not
// positive and finite.
SchedulingBound scheduling_lower_bound(std::span<const BoundLoop> loops,
                                       double attempts_per_slot = 1.0);

}  // namespace ncsmac::theory
