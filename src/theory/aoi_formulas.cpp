#include "ncsmac/theory/aoi_formulas.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace ncsmac::theory {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

void require_nodes(int n) {
  if (n < 1) throw std::invalid_argument("theory: the number of nodes must be at least 1");
}

void require_probability(double p) {
  if (!(p > 0.0 && p <= 1.0)) {
    throw std::invalid_argument("theory: the access probability must lie in (0, 1]");
  }
}

void require_threshold(int delta) {
  if (delta < 1) throw std::invalid_argument("theory: the ADRA age threshold must be at least 1");
}

// The right-hand side of ADRA's fixed-point equation.
double adra_map(int n, int delta, double p, double q) {
  const double active_fraction = 1.0 / (static_cast<double>(delta) * p * q + 1.0 - p * q);
  return std::pow(1.0 - p * active_fraction, n - 1);
}

// Golden-section search for a minimum of `f` on [lo, hi]; returns the abscissa.
template <typename F>
double golden_section_minimum(F&& f, double lo, double hi, double tolerance) {
  const double inv_phi = (std::sqrt(5.0) - 1.0) / 2.0;
  double a = lo;
  double b = hi;
  double c = b - inv_phi * (b - a);
  double d = a + inv_phi * (b - a);
  double fc = f(c);
  double fd = f(d);
  while (b - a > tolerance) {
    if (fc <= fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - inv_phi * (b - a);
      fc = f(c);
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + inv_phi * (b - a);
      fd = f(d);
    }
  }
  return fc <= fd ? c : d;
}

}  // namespace

double round_robin_mean_aoi(int n) {
  require_nodes(n);
  return (static_cast<double>(n) + 1.0) / 2.0;
}

double slotted_aloha_mean_aoi(int n, double p) {
  require_nodes(n);
  require_probability(p);
  const double success = p * std::pow(1.0 - p, n - 1);
  return success > 0.0 ? 1.0 / success : kInfinity;
}

double slotted_aloha_optimal_p(int n) {
  require_nodes(n);
  return 1.0 / static_cast<double>(n);
}

// Where the fixed-point equation comes from (Chen, Gu, Liew 2020): between two deliveries a
// node is silent for δ − 1 slots and then active until its next success, a geometric number
// of slots with mean 1/(p q). So it is active a fraction 1/(δ p q + 1 − p q) of the time, and
// an attempt succeeds iff none of the N − 1 others transmits; treating the others as
// independent gives q = g(q) with g(q) = (1 − p / (δ p q + 1 − p q))^(N − 1).
//
// Why iterating from q = 1 converges to the largest root: δ ≥ 1, so the denominator
// 1 + (δ − 1) p q is non-decreasing in q, hence g is continuous and non-decreasing on [0, 1]
// and maps [0, 1] into [0, 1] (p / (…) ≤ p ≤ 1). From q_0 = 1 ≥ g(1) = q_1, monotonicity gives
// q_{k+1} = g(q_k) ≤ g(q_{k−1}) = q_k: the sequence decreases, is bounded below by 0, and by
// continuity its limit is a fixed point. Any fixed point q' ≤ 1 = q_0 satisfies
// q' = g(q') ≤ g(q_k) = q_{k+1} by induction, so the limit is the largest fixed point. (g can
// have three fixed points, the middle one unstable; the smaller stable one describes a jammed
// network.)
//
// Convergence is geometric with rate g'(q*) < 1 — a few hundred iterations in practice — but
// only like 1/k where the largest root is a double root (g tangent to the diagonal). That
// happens at ordinary inputs: p = 1 with (N, δ) = (2, 2) (root 0) or (3, 5) (root 1/4). So
// after kMaxIterations the iteration hands over to largest_root_by_bracketing, which finds the
// same root directly; a result that still fails the fixed-point equation throws.
namespace {

// The largest root by bracketing. With m = N − 1 ≥ 1, c = (δ − 1) p and y = q^(1/m), the
// equation reads φ(y) = p with φ(y) = (1 − y)(1 + c y^m) on [0, 1], φ(0) = 1 ≥ p > 0 = φ(1).
// φ'(y) = −1 + c ψ(y) with ψ(y) = y^(m−1) (m − (m + 1) y), which rises on [0, y_ψ],
// y_ψ = (m − 1)/(m + 1), and falls after it; so φ falls, perhaps rises, then falls again.
//  - If c ψ(y_ψ) ≤ 1, φ is monotone: the only root lies in [0, 1].
//  - Otherwise φ has a local minimum y_lo in [0, y_ψ] and a local maximum y_hi in [y_ψ, 1].
//    If φ(y_hi) ≥ p the largest root is the one in [y_hi, 1], where φ falls; if not, φ < p
//    on [y_lo, 1] and the only root lies in [0, y_lo], where φ falls.
// Every case is one root on a stretch where φ − p changes sign from ≥ 0 to < 0: bisection.
double largest_root_by_bracketing(int n, int delta, double p) {
  const int m = n - 1;
  const double c = static_cast<double>(delta - 1) * p;
  const double md = static_cast<double>(m);
  const auto phi = [m, c](double y) { return (1.0 - y) * (1.0 + c * std::pow(y, m)); };
  const auto dphi = [m, md, c](double y) {
    return -1.0 + c * std::pow(y, m - 1) * (md - (md + 1.0) * y);
  };
  // The point of [lo, hi] where `fn` changes sign from `fn(lo) ≥ 0` (or ≤ 0 if !falling).
  const auto bisect = [](const auto& fn, double lo, double hi, bool falling) {
    for (int i = 0; i < 200 && hi - lo > 0.0; ++i) {
      const double mid = 0.5 * (lo + hi);
      if (mid <= lo || mid >= hi) break;
      if ((fn(mid) >= 0.0) == falling) {
        lo = mid;
      } else {
        hi = mid;
      }
    }
    return 0.5 * (lo + hi);
  };
  const auto excess = [&phi, p](double y) { return phi(y) - p; };
  const double y_psi = (md - 1.0) / (md + 1.0);
  double lo = 0.0;
  double hi = 1.0;
  if (dphi(y_psi) > 0.0) {
    const double y_hi = bisect(dphi, y_psi, 1.0, true);   // φ' from > 0 to < 0
    // At a tangency (φ(y_hi) = p, a double root) φ − p is flat to rounding level for
    // |y − y_hi| up to ~1e-8, so take y_hi itself, which is accurate (a simple root of φ').
    if (std::abs(phi(y_hi) - p) <= 1e-14) return std::pow(y_hi, m);
    if (phi(y_hi) > p) {
      lo = y_hi;
    } else {
      hi = y_psi > 0.0 ? bisect(dphi, 0.0, y_psi, false) : 0.0;  // φ' from < 0 to > 0
    }
  }
  return std::pow(bisect(excess, lo, hi, true), m);
}

}  // namespace

double adra_success_probability(int n, int delta, double p) {
  require_nodes(n);
  require_threshold(delta);
  require_probability(p);
  constexpr double kStepTolerance = 1e-15;
  constexpr long kMaxIterations = 20'000;
  constexpr double kResidualTolerance = 1e-12;
  double q = 1.0;
  for (long iteration = 0; iteration < kMaxIterations; ++iteration) {
    const double next = adra_map(n, delta, p, q);
    const double step = q - next;  // ≥ 0 up to rounding (monotone iteration)
    q = next;
    if (step <= kStepTolerance) return q;
  }
  // Slow convergence: a (near-)tangency. q is still an upper bound of the largest root.
  const double root = std::min(q, largest_root_by_bracketing(n, delta, p));
  if (std::abs(adra_map(n, delta, p, root) - root) <= kResidualTolerance) return root;
  throw std::runtime_error("adra_success_probability: the fixed-point iteration did not converge"
                           " (N = " + std::to_string(n) + ", delta = " + std::to_string(delta) +
                           ", p = " + std::to_string(p) + ")");
}

double adra_mean_aoi(int n, int delta, double p) {
  const double q = adra_success_probability(n, delta, p);
  const double success = p * q;
  if (!(success > 0.0)) return kInfinity;
  const double d = static_cast<double>(delta);
  return d / 2.0 + 1.0 / success - d / (2.0 * (d * success + 1.0 - success));
}

AdraOptimum adra_optimum(int n, double max_delta_factor) {
  require_nodes(n);
  if (!(max_delta_factor > 0.0) || !std::isfinite(max_delta_factor)) {
    throw std::invalid_argument("adra_optimum: max_delta_factor must be positive and finite");
  }
  const int max_delta =
      std::max(1, static_cast<int>(std::floor(max_delta_factor * static_cast<double>(n))));
  // The grid p = k / M, k = 1..M, is fine enough that a grid neighbourhood of the best point
  // holds the minimiser (the optimal p is of order 1/N, so M grows with N).
  const int grid = std::max(200, 20 * n);
  const double spacing = 1.0 / static_cast<double>(grid);
  AdraOptimum best;
  best.mean_aoi = kInfinity;
  for (int delta = 1; delta <= max_delta; ++delta) {
    const auto aoi = [n, delta](double p) { return adra_mean_aoi(n, delta, p); };
    int best_k = grid;
    double best_grid_aoi = kInfinity;
    for (int k = 1; k <= grid; ++k) {
      const double value = aoi(static_cast<double>(k) * spacing);
      if (value < best_grid_aoi) {
        best_grid_aoi = value;
        best_k = k;
      }
    }
    if (!std::isfinite(best_grid_aoi)) continue;
    const double lo = static_cast<double>(best_k - 1) * spacing;  // f(0) = +inf: never evaluated
    const double hi = std::min(1.0, static_cast<double>(best_k + 1) * spacing);
    double p = golden_section_minimum(aoi, lo, hi, 1e-12);
    double value = aoi(p);
    if (best_grid_aoi < value) {  // the search bracket's edge (e.g. p = 1) is the minimum
      p = static_cast<double>(best_k) * spacing;
      value = best_grid_aoi;
    }
    if (value < best.mean_aoi) best = AdraOptimum{delta, p, value};
  }
  return best;
}

double pure_aloha_success_probability(double offered_load) {
  if (!(offered_load >= 0.0) || !std::isfinite(offered_load)) {
    throw std::invalid_argument("pure ALOHA: the offered load must be finite and non-negative");
  }
  return std::exp(-2.0 * offered_load);
}

double pure_aloha_throughput(double offered_load) {
  return offered_load * pure_aloha_success_probability(offered_load);
}

double whittle_index(long h, double r, const std::function<double(long)>& f,
                     WhittleSeriesOptions options) {
  if (h < 1) throw std::invalid_argument("whittle_index: the age h must be at least 1");
  if (!(r > 0.0 && r <= 1.0)) {
    throw std::invalid_argument("whittle_index: the success probability must lie in (0, 1]");
  }
  double penalty_sum = 0.0;  // S(h)
  for (long k = 1; k <= h; ++k) penalty_sum += f(k);

  // T(h+1): the ratio of consecutive terms, (1 − r) f(h+1+j) / f(h+j), estimates the tail as
  // term · ρ / (1 − ρ); an upper bound when the ratios do not increase (e.g. f(h) = h^m or
  // geometric f). Terms that never shrink (ρ ≥ 1) exhaust max_terms or overflow.
  double tail_sum = 0.0;
  double weight = 1.0;  // (1 − r)^j
  double previous_term = 0.0;
  bool converged = false;
  for (long j = 0; j < options.max_terms; ++j) {
    const double value = f(h + 1 + j);
    const double term = weight * value;
    if (!std::isfinite(value) || !std::isfinite(term)) break;
    tail_sum += term;
    if (j > 0 && term < previous_term) {
      const double ratio = term / previous_term;
      if (term * ratio / (1.0 - ratio) <= options.relative_tolerance * tail_sum) {
        converged = true;
        break;
      }
    }
    previous_term = term;
    weight *= 1.0 - r;
  }
  if (!converged) {
    throw std::domain_error("whittle_index: the series T(h+1) = sum (1-r)^j f(h+1+j) does not"
                            " converge ((1 - r) times the growth factor of f is at least 1)");
  }
  return r * (r * static_cast<double>(h) * tail_sum - penalty_sum);
}

}  // namespace ncsmac::theory
