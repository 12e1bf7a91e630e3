#include "ncsmac/core/noise_stream.hpp"

#include <cmath>

#include "ncsmac/core/random_stream.hpp"

namespace ncsmac::noise_stream_detail {
namespace {

// Uniform on (0, 1]: 53 bits, never 0 (the tail takes its logarithm).
double open_closed01(State& state) { return static_cast<double>((next(state) >> 11) + 1) * 0x1.0p-53; }

// R + a with a from the tail beyond R (Marsaglia 1964, as in Marsaglia and Tsang 2000):
// a = −ln(U₁)/R and b = −ln(U₂), accepted when 2b > a².
double tail(State& state) {
  const double r = layer_x()[1];
  for (;;) {
    const double a = -std::log(open_closed01(state)) / r;
    const double b = -std::log(open_closed01(state));
    if (b + b > a * a) return r + a;
  }
}

}  // namespace

double normal_rejected(State& state, std::uint64_t u) {
  const double* const xs = layer_x();
  const double* const ys = layer_y();
  for (;;) {
    const std::uint64_t layer = u >> kLayerShift;
    const double x = magnitude(u);
    if (x < xs[layer + 1]) return with_sign(u, x);
    if (layer == 0) return with_sign(u, tail(state));
    // The wedge of layer i between x_{i+1} and x_i: a height y uniform on [y_i, y_{i+1}],
    // accepted under the density's curve f(x) = exp(−x²/2).
    const double y01 = static_cast<double>(next(state) >> 11) * 0x1.0p-53;
    const double y = ys[layer] + y01 * (ys[layer + 1] - ys[layer]);
    if (y < std::exp(-0.5 * (x * x))) return with_sign(u, x);
    u = next(state);
  }
}

State seed_state(std::uint64_t seed, std::uint64_t loop, std::uint64_t repetition) {
  // SplitMix64 from the name's last word: mix64(z) finalises z + φ, so mix64(c + kφ) is its
  // (k+1)-th output. mix64 is a bijection, so the four words differ and at most one is 0.
  const std::uint64_t c = stream_digest(seed, StreamPurpose::plant_noise, loop, repetition).c;
  constexpr std::uint64_t kGolden = 0x9e3779b97f4a7c15ULL;
  return State{mix64(c), mix64(c + kGolden), mix64(c + 2 * kGolden), mix64(c + 3 * kGolden)};
}

}  // namespace ncsmac::noise_stream_detail
