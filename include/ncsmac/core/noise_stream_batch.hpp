// Many loops' plant-noise streams stepped together: the states of NoiseStreams in
// structure-of-arrays form, one normal draw from each per call. Where the CPU has AVX2 four
// streams advance per instruction (xoshiro256++ in 64-bit lanes, the ziggurat's common case
// with gathers from the layer table) and a lane whose draw the common case rejects finishes
// on the scalar path; elsewhere each stream draws as NoiseStream::normal() does. Either way
// stream k gives the same doubles as a NoiseStream copied from it (noise_stream.hpp: the same
// integer and IEEE operations, no fused multiply-add).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "ncsmac/core/noise_stream.hpp"

namespace ncsmac {

class NoiseStreamBatch {
 public:
  // Which code draws: the best the CPU has, or the scalar one (for tests comparing the two).
  enum class Path { best, scalar };
  explicit NoiseStreamBatch(Path path = Path::best);

  // Appends `stream` as stream size() − 1 (its state from now on lives here).
  void add(const NoiseStream& stream);
  std::size_t size() const { return size_; }
  // size() rounded up to the lanes of one vector (4): normals() writes that many values.
  std::size_t padded_size() const { return s0_.size(); }
  // True when normals() runs the AVX2 code.
  bool vectorised() const { return avx2_; }

  // out[k] = the next standard normal of stream k for k < size(), out[size() .. padded_size())
  // = 0 (lanes of an all-zero state, which always draw 0). `out` has padded_size() entries.
  void normals(double* out);

  // Stream k as it stands (its next draws are those normals() would give it).
  NoiseStream stream(std::size_t k) const;

 private:
  std::vector<std::uint64_t> s0_, s1_, s2_, s3_;
  std::size_t size_ = 0;
  bool avx2_ = false;
};

}  // namespace ncsmac
