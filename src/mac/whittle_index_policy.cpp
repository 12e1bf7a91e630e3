#include "ncsmac/mac/whittle_index_policy.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "ncsmac/theory/aoi_formulas.hpp"

namespace ncsmac::mac {

WhittleIndexPolicy::WhittleIndexPolicy(RankingMetric metric) : metric_(metric) {}

double WhittleIndexPolicy::log_index(const LoopView& view) const {
  constexpr double minus_infinity = -std::numeric_limits<double>::infinity();
  if (view.estimated_age <= 0) return minus_infinity;
  const RankingPolicy metric{metric_, false};
  LoopView at_age = view;
  const auto log_f = [&](long age) {
    at_age.estimated_age = static_cast<Step>(age);
    return metric.log_metric(at_age);
  };
  const long h = static_cast<long>(view.estimated_age);
  const double log_f_h = log_f(h);
  if (log_f_h == minus_infinity) return minus_infinity;  // f = 0 up to Δ̃: a noiseless loop
  // f(k) / f(Δ̃): the index is homogeneous of degree 1 in f, so W = f(Δ̃) · W[f / f(Δ̃)].
  const auto scaled_f = [&](long age) { return std::exp(log_f(age) - log_f_h); };
  double p = std::min(view.reliability, 1.0);
  for (;;) {
    try {
      const double scaled_index = theory::whittle_index(h, p, scaled_f);
      return log_f_h + std::log(scaled_index);
    } catch (const std::domain_error&) {
      if (p == 1.0) throw;  // one term at p = 1: cannot diverge for a finite f
      p = 0.5 * (1.0 + p);
    }
  }
}

LoopId WhittleIndexPolicy::select([[maybe_unused]] TimeNs now, [[maybe_unused]] std::uint64_t grant,
                                  std::span<const LoopView> loops) {
  LoopArgmax argmax;
  for (const LoopView& view : loops) argmax.offer(view.loop, log_index(view));
  return argmax.best;
}

}  // namespace ncsmac::mac
