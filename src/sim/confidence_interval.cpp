#include "ncsmac/sim/confidence_interval.hpp"

#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <limits>

namespace ncsmac::sim {

Estimate estimate_mean(std::span<const double> values, double level) {
  Estimate estimate;
  double sum = 0.0;
  bool infinite = false;
  for (const double v : values) {
    if (std::isnan(v)) continue;
    if (std::isinf(v)) infinite = true;
    sum += v;
    ++estimate.count;
  }
  if (estimate.count == 0) {
    estimate.mean = std::numeric_limits<double>::quiet_NaN();
    return estimate;
  }
  const auto n = static_cast<double>(estimate.count);
  estimate.mean = sum / n;
  if (infinite || estimate.count < 2) return estimate;
  double squares = 0.0;
  for (const double v : values) {
    if (!std::isnan(v)) squares += (v - estimate.mean) * (v - estimate.mean);
  }
  const double standard_error = std::sqrt(squares / (n - 1.0) / n);
  const boost::math::students_t t(n - 1.0);
  estimate.half_width = boost::math::quantile(t, 0.5 + level / 2.0) * standard_error;
  return estimate;
}

}  // namespace ncsmac::sim
