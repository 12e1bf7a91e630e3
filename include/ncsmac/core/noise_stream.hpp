// A loop's plant-noise stream: the standard normal draws z of w = F z (paper eq. statespace),
// one stream per (experiment seed, loop, repetition) as every named stream (random_stream.hpp).
//
// The generator is xoshiro256++ (Blackman and Vigna, "Scrambled linear pseudorandom number
// generators", ACM TOMS 2021): four 64-bit words of state, a step of shifts, xors, adds and
// rotations only, so a kernel steps many loops' streams at once in SIMD lanes
// (noise_stream_batch.hpp) and gets each loop's numbers bit for bit. The normal draw is a
// 128-layer ziggurat (Marsaglia and Tsang, "The ziggurat method for generating random
// variables", J. Stat. Softw. 2000) on Boost's layer table: one output u gives a layer, a sign
// and a fraction; ~97 % of draws end there, the rest (a wedge or the tail) go on scalar in
// normal_rejected(). Every path uses the same integer and IEEE double operations (no fused
// multiply-add), so the scalar draw and a SIMD lane's give the same double.
//
// Only the plants' noise comes from here; every other stream (the MACs', the medium's, the
// phases) is a RandomStream, so who transmits and when never depends on this generator
// (docs/control.md, "Reproducible randomness", says which seeded results it set).
#pragma once

#include <bit>
#include <boost/random/normal_distribution.hpp>
#include <cstdint>

namespace ncsmac {

// xoshiro256++'s state and step, and the ziggurat's pieces that every path shares.
namespace noise_stream_detail {

struct State {
  std::uint64_t s0, s1, s2, s3;
};

constexpr std::uint64_t next(State& s) {
  const std::uint64_t result = std::rotl(s.s0 + s.s3, 23) + s.s0;
  const std::uint64_t t = s.s1 << 17;
  s.s2 ^= s.s0;
  s.s3 ^= s.s1;
  s.s1 ^= s.s2;
  s.s0 ^= s.s3;
  s.s2 ^= t;
  s.s3 = std::rotl(s.s3, 45);
  return result;
}

// One output u as the ziggurat reads it: the layer i = u >> 57 (0..127), the sign from bit 52,
// and r = 1.f − 1 ∈ [0, 1) with the low 52 bits as f's mantissa (exact); x = r·x_i.
constexpr std::uint64_t kFractionMask = (std::uint64_t{1} << 52) - 1;
constexpr std::uint64_t kOne = 0x3ff0000000000000ULL;  // 1.0's bits
constexpr int kLayerShift = 57;
constexpr int kSignToTop = 11;  // bit 52 moved to bit 63, the double's sign
constexpr std::uint64_t kSignBit = std::uint64_t{1} << 63;

// Boost's ziggurat table for N(0, 1) (Boost 1.74 and later): x_0 = V / f(R) (the base strip's
// width), x_1 = R = 3.44262 (where the tail starts), x_2 > ... > x_128 = 0; y_i = f(x_i) with
// f(x) = exp(−x²/2), y_0 = 0.
inline const double* layer_x() { return boost::random::detail::normal_table<double>::table_x; }
inline const double* layer_y() { return boost::random::detail::normal_table<double>::table_y; }

inline double magnitude(std::uint64_t u) {
  const double r = std::bit_cast<double>((u & kFractionMask) | kOne) - 1.0;
  return r * layer_x()[u >> kLayerShift];
}
inline double with_sign(std::uint64_t u, double magnitude) {
  return std::bit_cast<double>(std::bit_cast<std::uint64_t>(magnitude) ^ ((u << kSignToTop) & kSignBit));
}

// The draw that began with output u when r·x_i ≥ x_{i+1}: the tail (layer 0) or the wedge of
// layer i, then, if that rejects, whole new draws from `state` until one is accepted.
[[gnu::cold, gnu::noinline]] double normal_rejected(State& state, std::uint64_t u);

// The normal draw on `state`: the common case inline, the rest out of line.
inline double normal(State& state) {
  const std::uint64_t u = next(state);
  const double x = magnitude(u);
  if (x < layer_x()[(u >> kLayerShift) + 1]) [[likely]] return with_sign(u, x);
  return normal_rejected(state, u);
}

// The state of the stream (seed, plant_noise, loop, repetition): four SplitMix64 outputs of
// the stream's name (random_stream.hpp's derivation), never all zero.
State seed_state(std::uint64_t seed, std::uint64_t loop, std::uint64_t repetition);

}  // namespace noise_stream_detail

class NoiseStream {
 public:
  // The plant noise of loop `loop` (its id: 1, 2, ...) in repetition `repetition`.
  NoiseStream(std::uint64_t seed, std::uint64_t loop, std::uint64_t repetition = 0)
      : state_(noise_stream_detail::seed_state(seed, loop, repetition)) {}
  // The stream in this state (a NoiseStreamBatch's lane handed back).
  explicit NoiseStream(const noise_stream_detail::State& state) : state_(state) {}

  // 64 uniformly distributed bits (xoshiro256++'s output).
  std::uint64_t bits() { return noise_stream_detail::next(state_); }
  // Standard normal N(0, 1).
  double normal() { return noise_stream_detail::normal(state_); }

  const noise_stream_detail::State& state() const { return state_; }

 private:
  noise_stream_detail::State state_;
};

}  // namespace ncsmac
