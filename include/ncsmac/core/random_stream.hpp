// Reproducible random numbers. Every consumer (a loop's plant noise, a node's MAC coin
// flips, a link's losses, ...) draws from its own named stream, derived from the experiment
// seed, the stream's purpose and an index (loop id, node id, repetition). Results therefore
// depend on neither thread count nor the order in which loops are stepped.
//
// The generator is PCG64 (Debian's libpcg-cpp-dev). std:: distributions differ between
// standard libraries, so uniform values come from the raw 64-bit output here and normal
// values from Boost.Random's ziggurat (header code, the same wherever Boost 1.74 is).
#pragma once

#include <boost/random/normal_distribution.hpp>
#include <cstdint>
#include <pcg_random.hpp>

namespace ncsmac {

// What a stream is for; part of the derivation, so two purposes never share numbers.
enum class StreamPurpose : std::uint64_t {
  plant_noise = 1,
  initial_state = 2,
  mac_node = 3,
  mac_gateway = 4,
  medium = 5,
  timing = 6,
  test = 99,
};

class RandomStream {
 public:
  // The stream for (seed, purpose, index); e.g. (experiment seed, plant_noise, loop id).
  // `repetition` separates independent repetitions of one experiment.
  RandomStream(std::uint64_t seed, StreamPurpose purpose, std::uint64_t index,
               std::uint64_t repetition = 0);

  // 64 uniformly distributed bits.
  std::uint64_t bits() { return engine_(); }

  // Uniform on [0, 1), 53 bits of resolution.
  double uniform01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

  // True with probability p (p ≤ 0: never, p ≥ 1: always).
  bool bernoulli(double p) { return uniform01() < p; }

  // bernoulli(p) drawn again and again until one succeeds or `limit` failed: the failures
  // before the success, or `limit` when none succeeded (it then drew `limit` trials; else one
  // more than it returns). A node that decides coming slots' coins in advance.
  std::uint64_t failures_before_success(double p, std::uint64_t limit) {
    std::uint64_t failures = 0;
    while (failures < limit && !bernoulli(p)) ++failures;
    return failures;
  }

  // Uniform integer in [0, n) for n ≥ 1, without modulo bias (Lemire, "Fast random integer
  // generation in an interval", ACM TOMACS 2019): the high word of draw · n, unless the low
  // word falls below 2^64 mod n, where the draw is rejected and another taken (inline: the
  // simulator draws a processing jitter per transmission; the rejection is out of line).
  std::uint64_t below(std::uint64_t n) {
    const pcg_extras::pcg128_t product = pcg_extras::pcg128_t(engine_()) * n;
    const auto low = static_cast<std::uint64_t>(product);
    if (low < n) [[unlikely]] return below_after(n, product);
    return static_cast<std::uint64_t>(product >> 64);
  }

  // Standard normal N(0, 1): boost::random::normal_distribution<double>(0, 1) on the engine
  // (Boost's normal_distribution is stateless, so the stream's whole state is the engine's and
  // copying a RandomStream copies its future exactly). The plants' noise draws from a
  // NoiseStream instead (noise_stream.hpp).
  double normal() { return boost::random::normal_distribution<double>(0.0, 1.0)(engine_); }

 private:
  // below() from its first product on, when that product's low word is below n.
  std::uint64_t below_after(std::uint64_t n, pcg_extras::pcg128_t product);

  pcg64 engine_;
};

// SplitMix64 finaliser: a bijective 64-bit mixer used to derive stream seeds.
std::uint64_t mix64(std::uint64_t x);

// The chained mixing of a stream's name (seed, purpose, index, repetition): a, then b with
// the index, then c with the repetition. A generator's seed is made from these words.
struct StreamDigest {
  std::uint64_t a, b, c;
};
StreamDigest stream_digest(std::uint64_t seed, StreamPurpose purpose, std::uint64_t index,
                           std::uint64_t repetition);

}  // namespace ncsmac
