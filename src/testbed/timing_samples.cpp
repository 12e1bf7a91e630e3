#include "ncsmac/testbed/timing_samples.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ncsmac::testbed {

void TimingSamples::merge(const TimingSamples& other) {
  samples_.insert(samples_.end(), other.samples_.begin(), other.samples_.end());
}

TimingSummary TimingSamples::summary() const {
  TimingSummary s;
  s.count = samples_.size();
  if (samples_.empty()) return s;
  s.p50_ns = nearest_rank_percentile(samples_, 50);
  s.p99_ns = nearest_rank_percentile(samples_, 99);
  s.max_ns = *std::max_element(samples_.begin(), samples_.end());
  return s;
}

std::int64_t nearest_rank_percentile(std::vector<std::int64_t> samples, double percent) {
  if (!(percent > 0 && percent <= 100))
    throw std::invalid_argument("percentile: allowed is 0 < percent <= 100");
  if (samples.empty()) return 0;
  // Rank ⌈p/100 · n⌉, 1-based.
  const auto rank =
      static_cast<std::size_t>(std::ceil(percent / 100.0 * static_cast<double>(samples.size())));
  const std::size_t index = std::max<std::size_t>(rank, 1) - 1;
  std::nth_element(samples.begin(), samples.begin() + static_cast<std::ptrdiff_t>(index),
                   samples.end());
  return samples[index];
}

}  // namespace ncsmac::testbed
