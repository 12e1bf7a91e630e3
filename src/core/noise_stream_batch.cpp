#include "ncsmac/core/noise_stream_batch.hpp"

#include "ncsmac/core/cpu_features.hpp"

#ifdef NCSMAC_AVX2_PATHS
#include <immintrin.h>
#endif

namespace ncsmac {
namespace {

using noise_stream_detail::State;

constexpr std::size_t kLanes = 4;

// Lane k's state out of the arrays and back.
State load_state(const std::uint64_t* s0, const std::uint64_t* s1, const std::uint64_t* s2,
                 const std::uint64_t* s3, std::size_t k) {
  return State{s0[k], s1[k], s2[k], s3[k]};
}
void store_state(const State& state, std::uint64_t* s0, std::uint64_t* s1, std::uint64_t* s2,
                 std::uint64_t* s3, std::size_t k) {
  s0[k] = state.s0;
  s1[k] = state.s1;
  s2[k] = state.s2;
  s3[k] = state.s3;
}

void normals_scalar(std::uint64_t* s0, std::uint64_t* s1, std::uint64_t* s2, std::uint64_t* s3,
                    std::size_t lanes, double* out) {
  for (std::size_t k = 0; k < lanes; ++k) {
    State state = load_state(s0, s1, s2, s3, k);
    out[k] = noise_stream_detail::normal(state);
    store_state(state, s0, s1, s2, s3, k);
  }
}

#ifdef NCSMAC_AVX2_PATHS
[[gnu::target("avx2")]] inline __m256i rotl_avx2(__m256i v, int bits) {
  return _mm256_or_si256(_mm256_slli_epi64(v, bits), _mm256_srli_epi64(v, 64 - bits));
}

// noise_stream_detail::next and normal, four lanes at a time, each operation the scalar one.
[[gnu::target("avx2")]] void normals_avx2(std::uint64_t* s0, std::uint64_t* s1, std::uint64_t* s2,
                                          std::uint64_t* s3, std::size_t lanes, double* out) {
  namespace d = noise_stream_detail;
  const double* const xs = d::layer_x();
  const __m256i fraction_mask = _mm256_set1_epi64x(static_cast<long long>(d::kFractionMask));
  const __m256i one_bits = _mm256_set1_epi64x(static_cast<long long>(d::kOne));
  const __m256i sign_bit = _mm256_set1_epi64x(static_cast<long long>(d::kSignBit));
  const __m256d one = _mm256_set1_pd(1.0);
  for (std::size_t k = 0; k < lanes; k += kLanes) {
    auto* p0 = reinterpret_cast<__m256i*>(s0 + k);
    auto* p1 = reinterpret_cast<__m256i*>(s1 + k);
    auto* p2 = reinterpret_cast<__m256i*>(s2 + k);
    auto* p3 = reinterpret_cast<__m256i*>(s3 + k);
    __m256i a = _mm256_loadu_si256(p0), b = _mm256_loadu_si256(p1);
    __m256i c = _mm256_loadu_si256(p2), e = _mm256_loadu_si256(p3);
    const __m256i u = _mm256_add_epi64(rotl_avx2(_mm256_add_epi64(a, e), 23), a);
    const __m256i t = _mm256_slli_epi64(b, 17);
    c = _mm256_xor_si256(c, a);
    e = _mm256_xor_si256(e, b);
    b = _mm256_xor_si256(b, c);
    a = _mm256_xor_si256(a, e);
    c = _mm256_xor_si256(c, t);
    e = rotl_avx2(e, 45);
    _mm256_storeu_si256(p0, a);
    _mm256_storeu_si256(p1, b);
    _mm256_storeu_si256(p2, c);
    _mm256_storeu_si256(p3, e);
    const __m256i layer = _mm256_srli_epi64(u, d::kLayerShift);
    const __m256d x_i = _mm256_i64gather_pd(xs, layer, 8);
    const __m256d x_next = _mm256_i64gather_pd(xs + 1, layer, 8);
    const __m256d r =
        _mm256_sub_pd(_mm256_castsi256_pd(_mm256_or_si256(_mm256_and_si256(u, fraction_mask), one_bits)), one);
    const __m256d x = _mm256_mul_pd(r, x_i);
    const __m256i sign = _mm256_and_si256(_mm256_slli_epi64(u, d::kSignToTop), sign_bit);
    _mm256_storeu_pd(out + k, _mm256_castsi256_pd(_mm256_xor_si256(_mm256_castpd_si256(x), sign)));
    const int accepted = _mm256_movemask_pd(_mm256_cmp_pd(x, x_next, _CMP_LT_OQ));
    if (accepted != 0xf) [[unlikely]] {
      alignas(32) std::uint64_t outputs[kLanes];
      _mm256_store_si256(reinterpret_cast<__m256i*>(outputs), u);
      for (std::size_t j = 0; j < kLanes; ++j) {
        if ((accepted >> j) & 1) continue;
        State state = load_state(s0, s1, s2, s3, k + j);
        out[k + j] = d::normal_rejected(state, outputs[j]);
        store_state(state, s0, s1, s2, s3, k + j);
      }
    }
  }
}

#else
// Without the AVX2 paths NoiseStreamBatch is never vectorised (cpu_has_avx2).
void normals_avx2(std::uint64_t* s0, std::uint64_t* s1, std::uint64_t* s2, std::uint64_t* s3,
                  std::size_t lanes, double* out) {
  normals_scalar(s0, s1, s2, s3, lanes, out);
}
#endif

}  // namespace

NoiseStreamBatch::NoiseStreamBatch(Path path)
    : avx2_(path == Path::best && cpu_has_avx2()) {}

void NoiseStreamBatch::add(const NoiseStream& stream) {
  if (size_ == s0_.size()) {
    for (std::vector<std::uint64_t>* words : {&s0_, &s1_, &s2_, &s3_}) words->resize(size_ + kLanes, 0);
  }
  const State& state = stream.state();
  store_state(state, s0_.data(), s1_.data(), s2_.data(), s3_.data(), size_);
  ++size_;
}

void NoiseStreamBatch::normals(double* out) {
  if (avx2_) {
    normals_avx2(s0_.data(), s1_.data(), s2_.data(), s3_.data(), s0_.size(), out);
  } else {
    normals_scalar(s0_.data(), s1_.data(), s2_.data(), s3_.data(), s0_.size(), out);
  }
}

NoiseStream NoiseStreamBatch::stream(std::size_t k) const {
  return NoiseStream(load_state(s0_.data(), s1_.data(), s2_.data(), s3_.data(), k));
}

}  // namespace ncsmac
