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

namespace random_stream_detail {
// a⁻¹ mod 2^128 for an odd a, by Newton's iteration x ← x·(2 − a·x): each doubles the low bits
// that are right, and x = a starts with 3 (a·a ≡ 1 mod 8), so 6 give 192 ≥ 128.
constexpr pcg_extras::pcg128_t inverse_mod_2_128(pcg_extras::pcg128_t a) {
  pcg_extras::pcg128_t x = a;
  for (int k = 0; k < 6; ++k) x *= 2 - a * x;
  return x;
}
}  // namespace random_stream_detail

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

  // Uniform integer in [0, n) for n ≥ 1, without modulo bias (Lemire's method).
  std::uint64_t below(std::uint64_t n);

  // Standard normal N(0, 1): boost::random::normal_distribution<double>(0, 1) on the engine
  // (Boost's normal_distribution is stateless, so the stream's whole state is the engine's and
  // copying a RandomStream copies its future exactly). Boost's code, inline, as the event
  // engine's control steps call it.
  double normal() { return boost::random::normal_distribution<double>(0.0, 1.0)(engine_); }

  // normal(), bit for bit and consuming the engine alike, with the ziggurat's common case
  // spelled out for a kernel that draws for many loops in a row (the batched ideal engine):
  // Boost turns one 64-bit output u into a layer i = (u mod 256) / 2, a sign from its lowest
  // bit and a fraction r of the bits above its eighth (bit 11 cleared, scaled by 2^-56), and
  // accepts x = r·x_i when x < x_{i+1}, about 99 % of the draws. Otherwise (the tail or a wedge)
  // the engine is put back to before u and Boost's own distribution draws, so the rare paths
  // are Boost's code itself. The event engine keeps normal(): inlined into its sampling path
  // this one made it 7-10 % slower (bench/README.md, issue 17's sections).
  double normal_inline() {
    const std::uint64_t u = engine_();
    const double* const layers = boost::random::detail::normal_table<double>::table_x;
    const std::uint64_t layer = (u & 0xffU) >> 1;
    const std::uint64_t fraction = (u & ~std::uint64_t{1U << 11}) >> 8;  // < 2^56: exact as int64
    const double x = static_cast<double>(static_cast<std::int64_t>(fraction)) * 0x1.0p-56 * layers[layer];
    // Boost returns x·sign·σ + μ with σ = 1 and μ = 0: the + 0.0 turns −0 into +0 as it does.
    if (x < layers[layer + 1]) [[likely]] return ((u & 1U) != 0 ? x : -x) + 0.0;
    return normal_again();
  }

 private:
  // PCG64 that can step back: the LCG's step s' = a·s + c undone as s = a⁻¹·(s' − c) mod 2^128.
  class Engine : public pcg64 {
   public:
    explicit Engine(const pcg64& from) : pcg64(from) {}
    void step_back() { state_ = (state_ - increment()) * kInverseMultiplier; }

   private:
    static constexpr pcg_extras::pcg128_t kInverseMultiplier =
        random_stream_detail::inverse_mod_2_128(multiplier());
    static_assert(kInverseMultiplier * multiplier() == 1);
  };
  // The draw normal_inline() did not accept: the engine stepped back before it, Boost's own draw.
  [[gnu::cold, gnu::noinline]] double normal_again();

  Engine engine_;
};

// SplitMix64 finaliser: a bijective 64-bit mixer used to derive stream seeds.
std::uint64_t mix64(std::uint64_t x);

}  // namespace ncsmac
