// Tests for src/core/noise_stream_batch.cpp: every lane of the batch (the AVX2 code where the
// CPU has it, and the scalar code) gives its NoiseStream's doubles bit for bit, on every path
// of the normal draw, with any number of streams.
#include "ncsmac/core/noise_stream_batch.hpp"

#include <bit>
#include <cstdint>
#include <gtest/gtest.h>
#include <vector>

#include "ncsmac/core/cpu_features.hpp"

namespace ncsmac {
namespace {

constexpr std::uint64_t kSeed = 20240601;

// The path draw `stream.normal()` will take, told from its first output.
enum Path { kCommon, kTail, kWedge };
Path path_of(NoiseStream stream) {
  namespace d = noise_stream_detail;
  const std::uint64_t u = stream.bits();
  if (d::magnitude(u) < d::layer_x()[(u >> d::kLayerShift) + 1]) return kCommon;
  return u >> d::kLayerShift == 0 ? kTail : kWedge;
}

struct Counts {
  std::uint64_t draws = 0, mismatches = 0, paths[3] = {0, 0, 0};
};

// `count` streams in a batch of `path`, against copies drawn one at a time, `steps` draws each.
Counts compare(NoiseStreamBatch::Path path, std::size_t count, int steps) {
  NoiseStreamBatch batch(path);
  std::vector<NoiseStream> scalar;
  for (std::size_t k = 0; k < count; ++k) {
    scalar.emplace_back(kSeed, k + 1, 5);
    batch.add(scalar.back());
  }
  EXPECT_EQ(batch.size(), count);
  EXPECT_EQ(batch.padded_size() % 4, 0U);
  EXPECT_LT(batch.padded_size() - count, 4U);
  std::vector<double> out(batch.padded_size(), -1.0);
  Counts counts;
  for (int t = 0; t < steps; ++t) {
    batch.normals(out.data());
    for (std::size_t k = 0; k < count; ++k) {
      ++counts.paths[path_of(scalar[k])];
      const double want = scalar[k].normal();
      counts.mismatches += std::bit_cast<std::uint64_t>(out[k]) != std::bit_cast<std::uint64_t>(want) ? 1 : 0;
      ++counts.draws;
    }
    for (std::size_t k = count; k < out.size(); ++k) {
      counts.mismatches += std::bit_cast<std::uint64_t>(out[k]) != 0 ? 1 : 0;  // padding: +0.0
    }
  }
  // The batch's streams handed back continue as the copies do.
  for (std::size_t k = 0; k < count; ++k) {
    EXPECT_EQ(batch.stream(k).bits(), NoiseStream(scalar[k]).bits()) << k;
  }
  return counts;
}

TEST(NoiseStreamBatch, UsesAvx2WhereTheCpuHasIt) {
  EXPECT_EQ(NoiseStreamBatch().vectorised(), cpu_has_avx2());
  EXPECT_FALSE(NoiseStreamBatch(NoiseStreamBatch::Path::scalar).vectorised());
}

TEST(NoiseStreamBatch, EveryLaneIsItsStreamBitForBitOnEveryPath) {
  // 19 streams (four full vectors and a fifth with one lane of padding) × 200 000 draws:
  // 3.8 M draws; with these seeds 2.7 % take a wedge and 0.06 % the tail.
  for (const auto path : {NoiseStreamBatch::Path::best, NoiseStreamBatch::Path::scalar}) {
    const Counts c = compare(path, 19, 200'000);
    EXPECT_EQ(c.mismatches, 0U);
    EXPECT_EQ(c.draws, 3'800'000U);
    EXPECT_GT(c.paths[kCommon], 3'600'000U);
    EXPECT_GT(c.paths[kWedge], 20'000U);
    EXPECT_GT(c.paths[kTail], 1'000U);
  }
}

TEST(NoiseStreamBatch, AnyNumberOfStreams) {
  for (const std::size_t count : {1U, 2U, 3U, 4U, 5U, 8U, 15U}) {
    const Counts c = compare(NoiseStreamBatch::Path::best, count, 20'000);
    EXPECT_EQ(c.mismatches, 0U) << count;
    EXPECT_GT(c.paths[kWedge], 0U) << count;
  }
  NoiseStreamBatch empty;
  EXPECT_EQ(empty.padded_size(), 0U);
  empty.normals(nullptr);  // nothing to draw, nothing written
}

}  // namespace
}  // namespace ncsmac
