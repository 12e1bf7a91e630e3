// Tests for src/core/noise_stream.cpp: the plant-noise stream's derivation and xoshiro256++
// outputs, and its normal draws on every path, against an independent Python implementation
// (tools/fixtures/make_noise_stream_fixtures.py, noise_stream_fixtures.inc); the draws against
// the standard normal distribution.
//
// Statistical checks use fixed seeds, so each is deterministic; the thresholds are chosen so
// that a correct generator would fail with probability ≈ 1e-4 or less for a random seed
// (5 standard errors for means, the 1 − 1e-4 quantile for chi-square and Kolmogorov–Smirnov).
#include "ncsmac/core/noise_stream.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <gtest/gtest.h>
#include <limits>
#include <string>
#include <vector>

#include "ncsmac/core/noise_stream_batch.hpp"

namespace ncsmac {
namespace {

#include "noise_stream_fixtures.inc"

constexpr std::uint64_t kSeed = 20240601;

TEST(NoiseStream, BitsAreXoshiro256PlusPlusOfTheStreamsName) {
  for (const BitsCase& c : kBitsCases) {
    NoiseStream stream(c.seed, c.loop, c.repetition);
    for (int i = 0; i < 8; ++i) {
      ASSERT_EQ(stream.bits(), c.bits[i]) << "seed " << c.seed << " loop " << c.loop << " rep "
                                          << c.repetition << " output " << i;
    }
  }
}

TEST(NoiseStream, NormalsAreTheReferenceZigguratsOnEveryPath) {
  NoiseStream stream(kNormalSeed, kNormalLoop, kNormalRepetition);
  std::size_t next_case = 0;
  std::vector<std::string> paths;
  for (int i = 0; i < kNormalDraws && next_case < std::size(kNormalCases); ++i) {
    const double z = stream.normal();
    const NormalCase& want = kNormalCases[next_case];
    if (want.index != i) continue;
    EXPECT_EQ(std::bit_cast<std::uint64_t>(z), std::bit_cast<std::uint64_t>(want.value))
        << "draw " << i << " (" << want.path << "): " << z << " against " << want.value;
    paths.emplace_back(want.path);
    ++next_case;
  }
  EXPECT_EQ(next_case, std::size(kNormalCases));
  for (const char* path : {"common", "tail", "wedge", "again"}) {
    EXPECT_NE(std::find(paths.begin(), paths.end(), path), paths.end()) << path;
  }
}

TEST(NoiseStream, CopiesRepeatAndNamesSeparate) {
  NoiseStream a(kSeed, 4, 2);
  for (int i = 0; i < 37; ++i) a.normal();
  NoiseStream b = a;
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.normal(), b.normal()) << i;
  // Other seeds, loops and repetitions share no output among their first 64.
  const auto first = [](NoiseStream s) {
    std::vector<std::uint64_t> out;
    for (int i = 0; i < 64; ++i) out.push_back(s.bits());
    return out;
  };
  const std::vector<std::uint64_t> base = first(NoiseStream(kSeed, 1, 0));
  for (const NoiseStream& other : {NoiseStream(kSeed + 1, 1, 0), NoiseStream(kSeed, 2, 0),
                                   NoiseStream(kSeed, 0, 0), NoiseStream(kSeed, 1, 1)}) {
    const std::vector<std::uint64_t> o = first(other);
    for (std::uint64_t v : o) EXPECT_EQ(std::count(base.begin(), base.end(), v), 0);
  }
}

// 4 M draws from 8 loops' streams, through the batch (the simulator's path); Φ(x) = erfc(−x/√2)/2.
std::vector<double> batch_draws(int per_stream) {
  NoiseStreamBatch batch;
  for (std::uint64_t loop = 1; loop <= 8; ++loop) batch.add(NoiseStream(kSeed, loop, 3));
  std::vector<double> out(batch.padded_size()), all;
  all.reserve(static_cast<std::size_t>(per_stream) * 8);
  for (int i = 0; i < per_stream; ++i) {
    batch.normals(out.data());
    all.insert(all.end(), out.begin(), out.begin() + 8);
  }
  return all;
}
double phi(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }
constexpr double kInfinity = std::numeric_limits<double>::infinity();

TEST(NoiseStream, NormalMomentsAndTails) {
  const std::vector<double> z = batch_draws(500'000);
  double s1 = 0, s2 = 0, s3 = 0, s4 = 0;
  for (const double v : z) {
    ASSERT_TRUE(std::isfinite(v));
    s1 += v;
    s2 += v * v;
    s3 += v * v * v;
    s4 += v * v * v * v;
  }
  const auto n = static_cast<double>(z.size());
  // For N(0,1): E z^k = 0, 1, 0, 3 and Var z^k = 1, 2, 15, 96, so the SE of the k-th sample
  // moment is √(Var z^k / N).
  EXPECT_NEAR(s1 / n, 0.0, 5.0 * std::sqrt(1.0 / n));
  EXPECT_NEAR(s2 / n, 1.0, 5.0 * std::sqrt(2.0 / n));
  EXPECT_NEAR(s3 / n, 0.0, 5.0 * std::sqrt(15.0 / n));
  EXPECT_NEAR(s4 / n, 3.0, 5.0 * std::sqrt(96.0 / n));
  // The tail beyond R = x_1 (the tail path), and beyond 4.5; binomial SE.
  for (const double edge : {noise_stream_detail::layer_x()[1], 4.5}) {
    const double p = std::erfc(edge / std::sqrt(2.0));
    const auto beyond = static_cast<double>(
        std::count_if(z.begin(), z.end(), [&](double v) { return std::abs(v) > edge; }));
    EXPECT_NEAR(beyond, n * p, 5.0 * std::sqrt(n * p * (1.0 - p))) << edge;
  }
}

TEST(NoiseStream, NormalPassesChiSquareAndKolmogorovSmirnov) {
  std::vector<double> z = batch_draws(500'000);
  const auto n = static_cast<double>(z.size());
  // 64 bins of width 1/8 on [−4, 4] and the two tails beyond: the wedges (each layer's edge
  // region) and the tail path each fill their own bins. 65 degrees of freedom; the critical
  // value is scipy's 1 − 1e-4 quantile (the fixture script).
  std::vector<double> counts(66, 0.0);
  for (const double v : z) {
    const double bin = std::floor((v + 4.0) * 8.0);
    counts[static_cast<std::size_t>(std::clamp(bin, -1.0, 64.0) + 1.0)] += 1.0;
  }
  double chi_square = 0;
  for (std::size_t b = 0; b < counts.size(); ++b) {
    const double lo = b == 0 ? -kInfinity : -4.0 + static_cast<double>(b - 1) / 8.0;
    const double hi = b == 65 ? kInfinity : -4.0 + static_cast<double>(b) / 8.0;
    const double expected = n * (phi(hi) - phi(lo));
    chi_square += (counts[b] - expected) * (counts[b] - expected) / expected;
  }
  EXPECT_LT(chi_square, kChiSquareCritical);
  // One-sample KS: asymptotically P(√N·D > x) ≈ 2e^{−2x²}, so x = 2.225 is the 1 − 1e-4 quantile.
  std::sort(z.begin(), z.end());
  double d = 0;
  for (std::size_t i = 0; i < z.size(); ++i) {
    const double cdf = phi(z[i]);
    d = std::max({d, cdf - static_cast<double>(i) / n, static_cast<double>(i + 1) / n - cdf});
  }
  EXPECT_LT(std::sqrt(n) * d, 2.225);
}

}  // namespace
}  // namespace ncsmac
