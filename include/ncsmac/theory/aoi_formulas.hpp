// Closed-form (and fixed-point) expressions from the age-of-information literature that the
// paper uses. They serve as independent references in tests of the simulator and to pick
// protocol defaults (SA's p, ADRA's δ and p). Sources are listed per function and in
// docs/theory.md. All ages are in slots, time-averaged over the network (every node alike).
//
// Conventions: the AoI of a node is 1 in the slot in which its update is delivered and grows
// by one per slot otherwise; a node's MAC decision in a slot uses the AoI it had at the start
// of that slot. Arguments out of range throw std::invalid_argument.
#pragma once

#include <functional>

namespace ncsmac::theory {

// Round robin with error-free delivery (paper eq. roundrobin_aoi): (N + 1) / 2. N ≥ 1.
double round_robin_mean_aoi(int n);

// Slotted ALOHA, every node transmitting its freshest update with probability p in every
// slot; an update gets through iff exactly one node transmits (Kaul & Yates 2012; paper
// eq. AoISA): 1 / (p (1 − p)^(N − 1)). N ≥ 1, p in (0, 1]; +inf when no slot can succeed
// (p = 1 with N ≥ 2).
double slotted_aloha_mean_aoi(int n, double p);
// The age-optimal access probability of slotted ALOHA, 1 / N.
double slotted_aloha_optimal_p(int n);

// ADRA (Chen, Gu, Liew 2020; paper eq. adrathreshold): a node transmits with probability p
// in a slot iff its AoI is at least δ. With every attempt assumed to succeed independently
// with probability q, renewal gives the mean AoI; a mean-field argument gives q as a fixed
// point (see the .cpp). Both are approximations for small N.
//
// The success probability of an attempt: the largest root in [0, 1] of
//   q = (1 − p / (δ p q + 1 − p q))^(N − 1),
// found by fixed-point iteration from q = 1, with a bracketing solve taking over where that
// converges too slowly (a double root). Throws std::runtime_error if the result does not
// satisfy the equation to 1e-12 (not seen; a safeguard). At a double root q is accurate only
// to about √ε ≈ 1e-8. δ ≥ 1, N ≥ 1, p in (0, 1].
double adra_success_probability(int n, int delta, double p);
// δ/2 + 1/(p q) − δ / (2 (δ p q + 1 − p q)) with q from adra_success_probability; equals
// slotted_aloha_mean_aoi at δ = 1; +inf when q = 0.
double adra_mean_aoi(int n, int delta, double p);

struct AdraOptimum {
  int delta = 1;
  double p = 1.0;
  double mean_aoi = 0.0;
};
// Minimises adra_mean_aoi over integer δ in [1, max(1, floor(max_delta_factor · N))] and p in
// (0, 1]: for each δ a coarse grid over p, then golden-section search around the best grid
// point (the paper mentions bisection; this is the same 1-D refinement without needing the
// derivative).
//
// Why the cap on δ: minimising the formula without it picks p = 0.8–1 and δ ≈ 2.0–2.5 N
// (N = 3..15), but such settings jam in simulation: once two nodes are active at the same
// time with p ≈ 1 they collide nearly every slot while more and more nodes cross the
// threshold. The default cap 1.5 N keeps the optimum out of that regime for N ≥ 3
// (protocol-notes.md, "Slotted ALOHA and ADRA"); at N = 2 the capped optimum is still
// δ = 3, p = 1. The optimum always lands on the cap. docs/theory.md has the table.
AdraOptimum adra_optimum(int n, double max_delta_factor = 1.5);

// Pure (unslotted) ALOHA with Poisson offered load G per frame time (Abramson 1970): a frame
// succeeds iff no other frame starts within one frame time either side of its start.
// Success probability e^(−2G) and throughput G e^(−2G) (maximum 1/(2e) at G = 1/2). G ≥ 0.
double pure_aloha_success_probability(double offered_load);
double pure_aloha_throughput(double offered_load);

// The Whittle index of a loop with per-attempt success probability r in (0, 1] and per-slot
// penalty f(h) at AoI h (protocol-notes.md, "Index policies"; Kadota et al. 2018 for
// f(h) = h, Tripathi & Modiano 2019 for general age penalties):
//   W(h) = r · [ r · h · T(h+1) − S(h) ],  S(h) = Σ_{k=1..h} f(k),
//   T(h+1) = Σ_{j≥0} (1 − r)^j f(h + 1 + j).
// f must be non-negative and non-decreasing (a penalty that grows with age). The series T is
// summed until the estimated remaining tail (from the ratio of the last two terms) is below
// `relative_tolerance` times the partial sum. Throws std::domain_error when the series does
// not converge: a term that is not finite, or terms that have not started shrinking fast
// enough within `max_terms` terms — which is what (1 − r) · (growth factor of f) ≥ 1 gives.
// h ≥ 1.
struct WhittleSeriesOptions {
  double relative_tolerance = 1e-13;
  long max_terms = 1'000'000;
};
double whittle_index(long h, double r, const std::function<double(long)>& f,
                     WhittleSeriesOptions options = {});

}  // namespace ncsmac::theory
