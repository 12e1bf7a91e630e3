// One measured timing quantity of a testbed process (timer lateness, slot-start error, poll
// round trip, sampling-to-controller delay), as its raw samples in steady-clock ns, and its
// summary: count, p50, p99 and max. Samples of several processes are merged before the
// summary, so a percentile is over every sample of the run.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace ncsmac::testbed {

struct TimingSummary {
  std::size_t count = 0;
  // Nearest-rank percentiles (the smallest sample with at least p % of the samples at or
  // below it); 0 without samples.
  std::int64_t p50_ns = 0;
  std::int64_t p99_ns = 0;
  std::int64_t max_ns = 0;
};

class TimingSamples {
 public:
  void add(std::int64_t ns) { samples_.push_back(ns); }
  void merge(const TimingSamples& other);
  const std::vector<std::int64_t>& samples() const { return samples_; }
  std::size_t size() const { return samples_.size(); }
  TimingSummary summary() const;

 private:
  std::vector<std::int64_t> samples_;
};

// The nearest-rank `percent` percentile (0 < percent ≤ 100) of `samples` (any order; 0 when
// empty). std::invalid_argument for a percent outside (0, 100].
std::int64_t nearest_rank_percentile(std::vector<std::int64_t> samples, double percent);

}  // namespace ncsmac::testbed
