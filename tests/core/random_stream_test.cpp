// Tests for src/core/random_stream.cpp: stream derivation (reproducible, distinct per
// seed/purpose/index/repetition), and the distributions uniform01, bernoulli, below, normal.
//
// Statistical checks use fixed seeds, so each is deterministic; the thresholds are chosen so
// that a correct generator would fail with probability ≈ 1e-4 or less for a random seed
// (5 standard errors for means; the 1 − 1e-4 quantile for chi-square and Kolmogorov–Smirnov).
#include "ncsmac/core/random_stream.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <gtest/gtest.h>
#include <vector>

namespace ncsmac {
namespace {

constexpr std::uint64_t kSeed = 20240601;

std::vector<std::uint64_t> draw_bits(RandomStream stream, int count) {
  std::vector<std::uint64_t> out;
  for (int i = 0; i < count; ++i) out.push_back(stream.bits());
  return out;
}

int equal_positions(const std::vector<std::uint64_t>& a, const std::vector<std::uint64_t>& b) {
  int equal = 0;
  for (std::size_t i = 0; i < a.size(); ++i) equal += a[i] == b[i] ? 1 : 0;
  return equal;
}

// Chi-square statistic of observed counts against equal expected counts.
double chi_square_uniform(const std::vector<double>& counts) {
  double total = 0;
  for (double c : counts) total += c;
  const double expected = total / static_cast<double>(counts.size());
  double chi2 = 0;
  for (double c : counts) chi2 += (c - expected) * (c - expected) / expected;
  return chi2;
}

TEST(Mix64, MatchesSplitMix64Reference) {
  // mix64(x) is the SplitMix64 output for state x (Vigna's splitmix64.c adds the golden
  // gamma, then mixes). Reference: splitmix64 seeded with 0 outputs 0xe220a8397b1dcdaf,
  // 0x6e789e6aa1b965f4, 0x06c45d188009454f; its state before the k-th output is (k−1)·γ.
  constexpr std::uint64_t gamma = 0x9e3779b97f4a7c15ULL;
  EXPECT_EQ(mix64(0), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(mix64(gamma), 0x6e789e6aa1b965f4ULL);
  EXPECT_EQ(mix64(2 * gamma), 0x06c45d188009454fULL);
}

TEST(RandomStream, PinnedFirstOutputsDetectDerivationChanges) {
  // Pinned on purpose, to catch an accidental change of the stream derivation (which would
  // silently change every published result). The values were computed by an independent
  // Python reimplementation of the header's recipe (SplitMix64 chaining, then pcg-cpp's
  // setseq XSL-RR 128/64: inc = 2·stream + 1, state = bump(state + inc), output after bump),
  // not copied from this code's output. The statistical tests below are the real checks.
  RandomStream stream(kSeed, StreamPurpose::test, 7, 3);
  EXPECT_EQ(stream.bits(), 0x8182cb7c18ea252cULL);
  EXPECT_EQ(stream.bits(), 0x3c28de05469dccf8ULL);
  EXPECT_EQ(stream.bits(), 0x0296537fd96d0c75ULL);
}

TEST(RandomStream, SameTupleGivesSameSequence) {
  const auto a = draw_bits(RandomStream(kSeed, StreamPurpose::plant_noise, 4, 2), 1000);
  const auto b = draw_bits(RandomStream(kSeed, StreamPurpose::plant_noise, 4, 2), 1000);
  EXPECT_EQ(a, b);
  RandomStream n1(kSeed, StreamPurpose::medium, 1);
  RandomStream n2(kSeed, StreamPurpose::medium, 1);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(n1.normal(), n2.normal()) << i;
}

TEST(RandomStream, DefaultRepetitionIsZero) {
  EXPECT_EQ(draw_bits(RandomStream(kSeed, StreamPurpose::timing, 3), 16),
            draw_bits(RandomStream(kSeed, StreamPurpose::timing, 3, 0), 16));
}

TEST(RandomStream, EachTupleComponentSelectsADifferentStream) {
  // Two unrelated streams agree on a 64-bit output with probability 2^-64 per position, so
  // any equal position among 256 would mean the streams are (shifted) copies.
  const auto base = draw_bits(RandomStream(kSeed, StreamPurpose::plant_noise, 1, 0), 256);
  const std::array<RandomStream, 6> others = {
      RandomStream(kSeed + 1, StreamPurpose::plant_noise, 1, 0),
      RandomStream(kSeed, StreamPurpose::initial_state, 1, 0),
      RandomStream(kSeed, StreamPurpose::mac_node, 1, 0),
      RandomStream(kSeed, StreamPurpose::plant_noise, 2, 0),
      RandomStream(kSeed, StreamPurpose::plant_noise, 0, 0),
      RandomStream(kSeed, StreamPurpose::plant_noise, 1, 1),
  };
  for (std::size_t k = 0; k < others.size(); ++k) {
    const auto other = draw_bits(others[k], 256);
    EXPECT_EQ(equal_positions(base, other), 0) << "variant " << k;
    // Also not a shifted copy: no output of one appears anywhere in the other.
    int shared = 0;
    for (std::uint64_t v : other) shared += std::count(base.begin(), base.end(), v) > 0 ? 1 : 0;
    EXPECT_EQ(shared, 0) << "variant " << k;
  }
}

TEST(RandomStream, SwappingIndexAndRepetitionGivesDifferentStreams) {
  // The derivation must not be symmetric in its inputs (loop 1 of repetition 2 is not loop 2
  // of repetition 1).
  EXPECT_EQ(equal_positions(draw_bits(RandomStream(kSeed, StreamPurpose::plant_noise, 1, 2), 64),
                            draw_bits(RandomStream(kSeed, StreamPurpose::plant_noise, 2, 1), 64)),
            0);
}

TEST(RandomStream, CopyContinuesTheSameFuture) {
  // The header promises the stream's whole state is the engine's (normal() keeps no cache),
  // so a copy taken mid-way yields exactly the original's continuation, normals included.
  RandomStream a(kSeed, StreamPurpose::test, 11);
  for (int i = 0; i < 37; ++i) a.normal();
  RandomStream b = a;
  for (int i = 0; i < 500; ++i) {
    ASSERT_EQ(a.normal(), b.normal()) << i;
    ASSERT_EQ(a.bits(), b.bits()) << i;
  }
}

TEST(RandomStream, BitsAreBalancedPerPosition) {
  // Each of the 64 bit positions is 1 with probability 1/2: count ~ Binomial(N, 1/2) with
  // standard error √N/2. 5.5 SE keeps the family of 64 checks below 1e-5 false alarms.
  constexpr int kN = 100000;
  RandomStream stream(kSeed, StreamPurpose::test, 21);
  std::array<int, 64> ones{};
  for (int i = 0; i < kN; ++i) {
    const std::uint64_t v = stream.bits();
    for (int b = 0; b < 64; ++b) ones[static_cast<std::size_t>(b)] += static_cast<int>((v >> b) & 1U);
  }
  const double se = std::sqrt(static_cast<double>(kN)) / 2.0;
  for (int b = 0; b < 64; ++b) {
    EXPECT_NEAR(ones[static_cast<std::size_t>(b)], kN / 2.0, 5.5 * se) << "bit " << b;
  }
}

TEST(RandomStream, Uniform01RangeResolutionMeanAndVariance) {
  constexpr int kN = 200000;
  RandomStream stream(kSeed, StreamPurpose::test, 1);
  double sum = 0;
  double sum_sq = 0;  // of (u − 1/2)²
  double lag_product = 0;
  double previous = 0.5;
  for (int i = 0; i < kN; ++i) {
    const double u = stream.uniform01();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    // 53 bits of resolution: u · 2^53 is an integer.
    ASSERT_EQ(std::floor(u * 0x1.0p53), u * 0x1.0p53);
    sum += u;
    sum_sq += (u - 0.5) * (u - 0.5);
    lag_product += (u - 0.5) * (previous - 0.5);
    previous = u;
  }
  const double n = kN;
  // Mean 1/2, Var(U) = 1/12: SE of the mean √(1/(12N)).
  EXPECT_NEAR(sum / n, 0.5, 5.0 * std::sqrt(1.0 / (12.0 * n)));
  // E(U − 1/2)² = 1/12 with Var((U − 1/2)²) = 1/80 − 1/144 = 1/180: SE √(1/(180N)).
  EXPECT_NEAR(sum_sq / n, 1.0 / 12.0, 5.0 * std::sqrt(1.0 / (180.0 * n)));
  // Lag-1 covariance 0 for independent draws; its SE is (1/12)/√N.
  EXPECT_NEAR(lag_product / n, 0.0, 5.0 * (1.0 / 12.0) / std::sqrt(n));
}

TEST(RandomStream, Uniform01HistogramIsFlat) {
  // 20 equal bins, 200000 draws; chi-square with 19 degrees of freedom, 1 − 1e-4 quantile 50.8.
  constexpr int kN = 200000;
  RandomStream stream(kSeed, StreamPurpose::test, 2);
  std::vector<double> counts(20, 0.0);
  for (int i = 0; i < kN; ++i) counts[static_cast<std::size_t>(stream.uniform01() * 20.0)] += 1;
  EXPECT_LT(chi_square_uniform(counts), 50.8);
}

TEST(RandomStream, DistinctStreamsAreUncorrelated) {
  // Sample correlation of two independent streams has SE ≈ 1/√N.
  constexpr int kN = 100000;
  RandomStream a(kSeed, StreamPurpose::plant_noise, 1);
  RandomStream b(kSeed, StreamPurpose::plant_noise, 2);
  double cross = 0;
  for (int i = 0; i < kN; ++i) cross += (a.uniform01() - 0.5) * (b.uniform01() - 0.5);
  const double correlation = (cross / kN) * 12.0;
  EXPECT_NEAR(correlation, 0.0, 5.0 / std::sqrt(static_cast<double>(kN)));
}

TEST(RandomStream, BernoulliExtremesAndFrequency) {
  RandomStream stream(kSeed, StreamPurpose::test, 3);
  for (int i = 0; i < 1000; ++i) {
    ASSERT_FALSE(stream.bernoulli(0.0));
    ASSERT_FALSE(stream.bernoulli(-0.5));
    ASSERT_TRUE(stream.bernoulli(1.0));
    ASSERT_TRUE(stream.bernoulli(1.5));
  }
  constexpr int kN = 100000;
  constexpr double p = 0.3;
  int hits = 0;
  for (int i = 0; i < kN; ++i) hits += stream.bernoulli(p) ? 1 : 0;
  // Binomial(N, p): SE √(N p (1 − p)).
  EXPECT_NEAR(hits, kN * p, 5.0 * std::sqrt(kN * p * (1.0 - p)));
}

// The same trials, one at a time: bernoulli(p) from a copy of the stream, counted until the
// first success; a p = 0 stream stops at the limit after exactly `limit` draws.
TEST(RandomStream, FailuresBeforeSuccessAreTheSingleTrials) {
  RandomStream stream(7, StreamPurpose::test, 3);
  for (const double p : {0.3, 0.05, 1.0}) {
    for (int k = 0; k < 200; ++k) {
      RandomStream one_by_one = stream;
      std::uint64_t expected = 0;
      while (expected < 64 && !one_by_one.bernoulli(p)) ++expected;
      ASSERT_EQ(stream.failures_before_success(p, 64), expected) << "p = " << p;
      ASSERT_EQ(stream.bits(), one_by_one.bits()) << "p = " << p;  // the same draws used
    }
  }
  RandomStream never = stream;
  RandomStream reference = stream;
  EXPECT_EQ(never.failures_before_success(0.0, 10), 10u);
  for (int k = 0; k < 10; ++k) reference.uniform01();
  EXPECT_EQ(never.bits(), reference.bits());
  EXPECT_EQ(never.failures_before_success(0.5, 0), 0u);  // no trial at all
  EXPECT_EQ(never.bits(), reference.bits());
}

TEST(RandomStream, BelowStaysInRange) {
  RandomStream stream(kSeed, StreamPurpose::test, 4);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(stream.below(1), 0U);
  for (std::uint64_t n : {2ULL, 3ULL, 7ULL, 1000ULL, 1ULL << 63, ~0ULL}) {
    for (int i = 0; i < 1000; ++i) ASSERT_LT(stream.below(n), n) << n;
  }
}

TEST(RandomStream, BelowSmallRangeIsUniform) {
  // n = 10, 100000 draws: chi-square with 9 degrees of freedom, 1 − 1e-4 quantile 33.72.
  constexpr int kN = 100000;
  RandomStream stream(kSeed, StreamPurpose::test, 5);
  std::vector<double> counts(10, 0.0);
  for (int i = 0; i < kN; ++i) counts[stream.below(10)] += 1;
  EXPECT_LT(chi_square_uniform(counts), 33.72);
}

TEST(RandomStream, BelowHugeRangeHasNoModuloOrMultiplyBias) {
  // n = 3·2^62. Without the rejection step, Lemire's floor(x·n / 2^64) maps two 64-bit inputs
  // to every output ≡ 0 (mod 3) and one to the others (P = 1/2, 1/4, 1/4); plain x mod n gives
  // outputs < 2^62 twice the weight. Unbiased, k mod 3 and k < 2^62 have exactly 1/3 each
  // (n is a multiple of 3). Chi-square, 2 degrees of freedom, 1 − 1e-4 quantile 18.42; the
  // biased variants would give ≈ 2500 here.
  constexpr int kN = 30000;
  constexpr std::uint64_t n = 3ULL << 62;
  RandomStream stream(kSeed, StreamPurpose::test, 6);
  std::vector<double> residues(3, 0.0);
  int low = 0;
  for (int i = 0; i < kN; ++i) {
    const std::uint64_t k = stream.below(n);
    residues[k % 3] += 1;
    low += k < (1ULL << 62) ? 1 : 0;
  }
  EXPECT_LT(chi_square_uniform(residues), 18.42);
  EXPECT_NEAR(low, kN / 3.0, 5.0 * std::sqrt(kN * (1.0 / 3.0) * (2.0 / 3.0)));
}

// below(n) is Lemire's method on the stream's own 64-bit outputs, draw for draw: the high word
// of x·n, with x drawn again while the low word is below 2^64 mod n. Recomputed here from a
// copy's bits() with the 128-bit product; n = 3·2^62 rejects a quarter of the draws (low word
// below 2^62), n = 1000 almost none, so both the first draw and the rejection path are compared.
TEST(RandomStream, BelowIsLemiresMethodOnTheStreamsBits) {
  __extension__ using u128 = unsigned __int128;
  for (const std::uint64_t n : {1000ULL, 3ULL << 62, ~0ULL}) {
    RandomStream stream(kSeed, StreamPurpose::test, 9);
    RandomStream reference = stream;
    const std::uint64_t threshold = (0 - n) % n;
    int rejected = 0;
    for (int i = 0; i < 4000; ++i) {
      u128 product = u128(reference.bits()) * n;
      while (static_cast<std::uint64_t>(product) < threshold) {
        ++rejected;
        product = u128(reference.bits()) * n;
      }
      ASSERT_EQ(stream.below(n), static_cast<std::uint64_t>(product >> 64)) << n << " draw " << i;
    }
    ASSERT_EQ(stream.bits(), reference.bits()) << n;  // as many outputs taken
    if (n == (3ULL << 62)) {
      EXPECT_GT(rejected, 800);  // 1000 expected
    }
  }
}

TEST(RandomStream, NormalMoments) {
  constexpr int kN = 200000;
  RandomStream stream(kSeed, StreamPurpose::test, 8);
  double s1 = 0, s2 = 0, s3 = 0, s4 = 0;
  int beyond3 = 0;
  for (int i = 0; i < kN; ++i) {
    const double z = stream.normal();
    ASSERT_TRUE(std::isfinite(z));
    s1 += z;
    s2 += z * z;
    s3 += z * z * z;
    s4 += z * z * z * z;
    beyond3 += std::abs(z) > 3.0 ? 1 : 0;
  }
  const double n = kN;
  // For N(0,1): E z^k = 0, 1, 0, 3 and Var z^k = 1, 2, 15, 96 (E z^{2k} − (E z^k)²), so the
  // SE of the k-th sample moment is √(Var z^k / N).
  EXPECT_NEAR(s1 / n, 0.0, 5.0 * std::sqrt(1.0 / n));
  EXPECT_NEAR(s2 / n, 1.0, 5.0 * std::sqrt(2.0 / n));
  EXPECT_NEAR(s3 / n, 0.0, 5.0 * std::sqrt(15.0 / n));
  EXPECT_NEAR(s4 / n, 3.0, 5.0 * std::sqrt(96.0 / n));
  // The ziggurat's tail: P(|z| > 3) = erfc(3/√2) ≈ 0.0026998; binomial SE.
  const double p3 = std::erfc(3.0 / std::sqrt(2.0));
  EXPECT_NEAR(beyond3, n * p3, 5.0 * std::sqrt(n * p3 * (1.0 - p3)));
}

TEST(RandomStream, NormalPassesKolmogorovSmirnov) {
  // One-sample KS against Φ(x) = erfc(−x/√2)/2. Asymptotically P(√N·D > x) ≈ 2e^{−2x²}, so
  // x = 2.225 is the 1 − 1e-4 quantile.
  constexpr int kN = 100000;
  RandomStream stream(kSeed, StreamPurpose::test, 9);
  std::vector<double> z(kN);
  for (double& v : z) v = stream.normal();
  std::sort(z.begin(), z.end());
  double d = 0;
  for (std::size_t i = 0; i < z.size(); ++i) {
    const double cdf = 0.5 * std::erfc(-z[i] / std::sqrt(2.0));
    const double lo = static_cast<double>(i) / kN;
    const double hi = static_cast<double>(i + 1) / kN;
    d = std::max({d, cdf - lo, hi - cdf});
  }
  EXPECT_LT(std::sqrt(static_cast<double>(kN)) * d, 2.225);
}

}  // namespace
}  // namespace ncsmac
