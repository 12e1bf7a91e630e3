#include "ncsmac/core/random_stream.hpp"

namespace ncsmac {

std::uint64_t mix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

StreamDigest stream_digest(std::uint64_t seed, StreamPurpose purpose, std::uint64_t index,
                           std::uint64_t repetition) {
  // Chained mixing keeps nearby inputs (loop 1 vs loop 2) far apart in a generator's state space.
  const std::uint64_t a = mix64(seed ^ mix64(static_cast<std::uint64_t>(purpose)));
  const std::uint64_t b = mix64(a ^ mix64(index + 0x632be59bd9b4e019ULL));
  const std::uint64_t c = mix64(b ^ mix64(repetition + 0x2545f4914f6cdd1dULL));
  return {a, b, c};
}

namespace {

// Seed and stream selector of a PCG64 for (seed, purpose, index, repetition).
pcg64 make_engine(std::uint64_t seed, StreamPurpose purpose, std::uint64_t index,
                  std::uint64_t repetition) {
  const auto [a, b, c] = stream_digest(seed, purpose, index, repetition);
  const pcg_extras::pcg128_t state = (pcg_extras::pcg128_t(mix64(c)) << 64) | mix64(c ^ a);
  const pcg_extras::pcg128_t stream = (pcg_extras::pcg128_t(b) << 64) | c;
  return pcg64(state, stream);
}

}  // namespace

RandomStream::RandomStream(std::uint64_t seed, StreamPurpose purpose, std::uint64_t index,
                           std::uint64_t repetition)
    : engine_(make_engine(seed, purpose, index, repetition)) {}

std::uint64_t RandomStream::below_after(std::uint64_t n, pcg_extras::pcg128_t product) {
  // Rejected while the low word is below 2^64 mod n (the first was below n, so maybe).
  const std::uint64_t threshold = (0 - n) % n;
  while (static_cast<std::uint64_t>(product) < threshold) {
    product = pcg_extras::pcg128_t(engine_()) * n;
  }
  return static_cast<std::uint64_t>(product >> 64);
}

}  // namespace ncsmac
