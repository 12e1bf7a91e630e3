// Mean and confidence interval over repetitions (paper: 99 % confidence intervals over 20
// repetitions), from Student's t distribution (Boost.Math).
#pragma once

#include <span>

namespace ncsmac::sim {

struct Estimate {
  double mean = 0;
  double half_width = 0;  // the interval is mean ± half_width; 0 for a single value
  std::size_t count = 0;
};

// Mean of the finite values and the `level` (e.g. 0.99) two-sided t interval of that mean.
// Non-finite values (a diverged run's +inf) make the mean +inf; NaN values are skipped.
Estimate estimate_mean(std::span<const double> values, double level = 0.99);

}  // namespace ncsmac::sim
