#include "ncsmac/mac/whittle_index_policy.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "ncsmac/theory/aoi_formulas.hpp"

namespace ncsmac::mac {

double WhittleIndexPolicy::log_score(const LoopView& view) const {
  constexpr double minus_infinity = -std::numeric_limits<double>::infinity();
  if (view.estimated_age <= 0) return minus_infinity;
  const long h = static_cast<long>(view.estimated_age);
  const double log_f_h = log_metric_at(view, view.estimated_age);
  if (log_f_h == minus_infinity) return minus_infinity;  // f = 0 up to Δ̃: a noiseless loop
  // f(k) / f(Δ̃): the index is homogeneous of degree 1 in f, so W = f(Δ̃) · W[f / f(Δ̃)].
  const auto scaled_f = [&](long age) {
    return std::exp(log_metric_at(view, static_cast<Step>(age)) - log_f_h);
  };
  double p = std::min(view.reliability, 1.0);
  for (;;) {
    try {
      return log_f_h + std::log(theory::whittle_index(h, p, scaled_f));
    } catch (const std::domain_error&) {
      if (p == 1.0) throw;  // one term at p = 1: cannot diverge for a finite f
      p = 0.5 * (1.0 + p);
    }
  }
}

}  // namespace ncsmac::mac
