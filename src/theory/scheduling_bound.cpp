#include "ncsmac/theory/scheduling_bound.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace ncsmac::theory {
namespace {

// One loop's cumulative metric and the inner minimum of the dual at a price.
class LoopTerm {
 public:
  LoopTerm(const BoundLoop& loop, std::size_t index, double attempts_per_slot)
      : copies_(static_cast<double>(loop.copies)) {
    const std::string name = "scheduling_lower_bound: loop " + std::to_string(index + 1);
    if (loop.metric_by_age.empty()) throw std::invalid_argument(name + ": empty metric table");
    if (loop.copies == 0) throw std::invalid_argument(name + ": copies must be >= 1, got 0");
    const double q = loop.success_probability;
    if (!(q > 0.0 && q <= 1.0)) {
      throw std::invalid_argument(name + ": success probability must be in (0, 1], got " +
                                  std::to_string(q));
    }
    const double rho = loop.period_in_slots;
    if (!(rho > 0.0 && std::isfinite(rho))) {
      throw std::invalid_argument(name + ": period_in_slots must be > 0 and finite, got " +
                                  std::to_string(rho));
    }
    // A delivery per own step costs 1 / (q ρ) attempts per slot: the price and the budget see
    // the loop as one of ρ = 1 with success probability q ρ.
    q_ = q * rho;
    cumulative_.reserve(loop.metric_by_age.size() + 1);
    metric_.reserve(loop.metric_by_age.size());
    cumulative_.push_back(0.0);
    double previous = 0.0;
    for (std::size_t age = 0; age < loop.metric_by_age.size(); ++age) {
      const double f = loop.metric_by_age[age];
      if (!std::isfinite(f) || f < 0.0 || f < previous) {
        throw std::invalid_argument(name + ": metric at age " + std::to_string(age + 1) +
                                    " must be finite, >= 0 and not below the age before; got " +
                                    std::to_string(f));
      }
      previous = f;
      // Where the sum overflows a double the table ends: ages beyond cost f(K) of the last
      // age kept, still a lower bound.
      if (!std::isfinite(cumulative_.back() + f)) break;
      cumulative_.push_back(cumulative_.back() + f);
      metric_.push_back(f);
    }
    // The fastest delivery rate: once per own step, and no more attempts than fit its slots.
    rate_limit_ = std::min(1.0, attempts_per_slot * q_);
    shortest_gap_ = static_cast<std::size_t>(std::ceil(1.0 / rate_limit_ - 1e-12));
  }

  struct Choice {
    double cost;  // h(x) + p x / (q ρ)
    double rate;  // x
  };

  // min over x in [0, rate limit] of h(x) + p x / (q ρ).
  Choice minimum(double price) const {
    const std::size_t longest = cumulative_.size() - 1;  // K
    const double tail = metric(longest);                 // f(K): the cost of never serving
    Choice best{tail, 0.0};
    if (shortest_gap_ <= longest) {
      // φ(k) = (S(k) + p / q) / k is unimodal in k (a convex function of x = 1/k sampled at
      // decreasing x): the first k whose successor is not cheaper.
      std::size_t lo = shortest_gap_;
      std::size_t hi = longest;
      while (lo < hi) {
        const std::size_t mid = lo + (hi - lo) / 2;
        if (at_gap(mid + 1, price) >= at_gap(mid, price)) {
          hi = mid;
        } else {
          lo = mid + 1;
        }
      }
      const double cost = at_gap(lo, price);
      if (cost < best.cost) best = {cost, 1.0 / static_cast<double>(lo)};
    }
    // The rate limit itself when its gap is no whole number: h is affine between the whole
    // gaps around it.
    if (rate_limit_ < 1.0) {
      const double gap = 1.0 / rate_limit_;
      const auto whole = static_cast<std::size_t>(std::floor(gap));
      if (whole >= 1 && whole < longest && gap > static_cast<double>(whole)) {
        const double interpolated =
            cumulative_[whole] + (gap - static_cast<double>(whole)) * metric(whole + 1);
        const double cost = rate_limit_ * interpolated + price * rate_limit_ / q_;
        if (cost < best.cost) best = {cost, rate_limit_};
      }
    }
    return best;
  }

  // q ρ: deliveries per own step of one attempt per slot.
  double success_probability() const { return q_; }
  double copies() const { return copies_; }

 private:
  double metric(std::size_t age) const { return metric_[age - 1]; }
  double at_gap(std::size_t k, double price) const {
    return (cumulative_[k] + price / q_) / static_cast<double>(k);
  }

  double q_ = 1.0;  // q ρ
  double copies_;
  double rate_limit_ = 1.0;
  std::vector<double> cumulative_;  // S(0) = 0, S(1), …, S(K)
  std::vector<double> metric_;      // f(1), …, f(K)
  std::size_t shortest_gap_ = 1;
};

struct DualPoint {
  double value;     // Σ_i m_i(p) − p c
  double slope;     // Σ_i x_i / (q_i ρ_i) − c, a supergradient
  std::vector<double> rates;
};

DualPoint dual_at(const std::vector<LoopTerm>& terms, double price, double attempts_per_slot) {
  DualPoint point{-price * attempts_per_slot, -attempts_per_slot, {}};
  point.rates.reserve(terms.size());
  for (const LoopTerm& term : terms) {
    const LoopTerm::Choice choice = term.minimum(price);
    point.value += term.copies() * choice.cost;
    point.slope += term.copies() * choice.rate / term.success_probability();
    point.rates.push_back(choice.rate);
  }
  return point;
}

}  // namespace

SchedulingBound scheduling_lower_bound(std::span<const BoundLoop> loops,
                                       double attempts_per_slot) {
  if (loops.empty()) throw std::invalid_argument("scheduling_lower_bound: no loops");
  if (!(attempts_per_slot > 0.0 && std::isfinite(attempts_per_slot))) {
    throw std::invalid_argument("scheduling_lower_bound: attempts_per_slot must be > 0, got " +
                                std::to_string(attempts_per_slot));
  }
  std::vector<LoopTerm> terms;
  terms.reserve(loops.size());
  for (std::size_t i = 0; i < loops.size(); ++i) terms.emplace_back(loops[i], i, attempts_per_slot);
  const double c = attempts_per_slot;
  double n = 0.0;
  for (const LoopTerm& term : terms) n += term.copies();

  SchedulingBound bound;
  DualPoint low = dual_at(terms, 0.0, c);
  if (low.slope <= 0.0) {  // the budget does not bind: every loop at its fastest rate
    bound.value = low.value / n;
    bound.attempts_per_slot = low.slope + c;
    bound.delivery_rates = std::move(low.rates);
    return bound;
  }
  // The dual is concave in p: bracket the p where its supergradient changes sign, then bisect.
  double lo = 0.0;
  double hi = 1.0;
  DualPoint high = dual_at(terms, hi, c);
  while (high.slope > 0.0 && std::isfinite(2.0 * hi)) {
    lo = hi;
    low = std::move(high);
    hi *= 2.0;
    high = dual_at(terms, hi, c);
  }
  for (int iteration = 0; iteration < 200 && hi - lo > 1e-15 * hi; ++iteration) {
    const double mid = 0.5 * (lo + hi);
    DualPoint at_mid = dual_at(terms, mid, c);
    if (at_mid.slope > 0.0) {
      lo = mid;
      low = std::move(at_mid);
    } else {
      hi = mid;
      high = std::move(at_mid);
    }
  }
  // Both ends are valid bounds; the maximum lies between them, where the minimising rates
  // jump. The rates shown mix the two ends' so that the attempts fill the slot.
  const bool high_is_better = high.value >= low.value;
  bound.value = (high_is_better ? high.value : low.value) / n;
  bound.price = high_is_better ? hi : lo;
  const double theta = high.slope < 0.0 ? -high.slope / (low.slope - high.slope) : 0.0;
  bound.delivery_rates.resize(terms.size());
  bound.attempts_per_slot = 0.0;
  for (std::size_t i = 0; i < terms.size(); ++i) {
    bound.delivery_rates[i] = theta * low.rates[i] + (1.0 - theta) * high.rates[i];
    bound.attempts_per_slot +=
        terms[i].copies() * bound.delivery_rates[i] / terms[i].success_probability();
  }
  return bound;
}

}  // namespace ncsmac::theory
