#pragma once
// The sweep's inner loop eight columns at a time (AVX2), for nearest reads in fixed point on a
// level in one array or a run in one tile. Per group of eight neighbouring columns: read their
// height codes (one gather), project them (in double, as the scalar loop does), compare with
// their y-buffer entries, draw the spans of those that draw one by one, raise the y-buffer. Same
// pixels as the scalar loop: each lane does the scalar loop's operations in the same order (no
// FMA: the functions are compiled for "avx2" without "fma", so a multiply and an add stay two
// roundings).
//
// Why it pays: on a large dataset most reads miss the caches, and the scalar loop, whose every
// drawing column (one in five) is a branch the predictor misses, keeps few of them in flight; a
// gather keeps eight. 1280x720 `fast` over the 4096^2 synthetic dataset: 0.55-0.78x CPU; on a
// 1024^2 map that stays in the L3 cache, the same as the scalar loop (within 4 %).
#include <cstdint>
#include <type_traits>

#include "sampler.hpp"
#include "strip.hpp"
#include "sweep_simd.hpp"

#if defined(__x86_64__)
#include <immintrin.h>
#define VOXEL_SWEEP_AVX2 1
#endif

namespace voxel {

#if VOXEL_SWEEP_AVX2

// The CPU has AVX2 and the loop is allowed (sweep_simd.hpp).
inline bool use_avx2() {
  static const bool yes = __builtin_cpu_supports("avx2");
  return yes && sweep_simd();
}

[[gnu::target("avx2")]] inline __m256i wide_clamp(__m256i v, std::int64_t n) {
  return _mm256_min_epi32(_mm256_max_epi32(v, _mm256_setzero_si256()), _mm256_set1_epi32(int(n - 1)));
}
// Texel indices of eight columns from their sample indices (i, j) (int32 lanes), as the reader's
// at() computes them. Only for levels and tiles of fewer than 2^31 texels (wide_ok()).
[[gnu::target("avx2")]] inline __m256i wide_index(const WrapReader<false, FixedLine>& r, __m256i i, __m256i j) {
  const __m256i wi = _mm256_and_si256(i, _mm256_set1_epi32(int(r.wmask)));
  const __m256i hj = _mm256_and_si256(j, _mm256_set1_epi32(int(r.hmask)));
  return _mm256_or_si256(_mm256_sll_epi32(hj, _mm_cvtsi32_si128(r.shift)), wi);
}
[[gnu::target("avx2")]] inline __m256i wide_index(const ClampReader<false, FixedLine>& r, __m256i i, __m256i j) {
  const __m256i two = _mm256_set1_epi32(2);
  i = wide_clamp(_mm256_sub_epi32(i, two), r.w);
  j = wide_clamp(_mm256_sub_epi32(j, two), r.h);
  return _mm256_add_epi32(_mm256_mullo_epi32(j, _mm256_set1_epi32(int(r.w))), i);
}
template <bool kPeriodic>
[[gnu::target("avx2")]] inline __m256i wide_index(const OneTileReader<false, FixedLine, kPeriodic>& r, __m256i i,
                                                  __m256i j) {
  if constexpr (!kPeriodic) {
    const __m256i two = _mm256_set1_epi32(2);
    i = wide_clamp(_mm256_sub_epi32(i, two), r.w);
    j = wide_clamp(_mm256_sub_epi32(j, two), r.h);
  }
  const __m256i mask = _mm256_set1_epi32(int(r.mask));
  return _mm256_add_epi32(_mm256_mullo_epi32(_mm256_and_si256(j, mask), _mm256_set1_epi32(int(r.stride))),
                          _mm256_and_si256(i, mask));
}

// The readers wide_index() knows, also inside a Shifted.
template <class Reader>
struct Wide : std::false_type {};
template <>
struct Wide<WrapReader<false, FixedLine>> : std::true_type {};
template <>
struct Wide<ClampReader<false, FixedLine>> : std::true_type {};
template <bool kPeriodic>
struct Wide<OneTileReader<false, FixedLine, kPeriodic>> : std::true_type {};
template <class Reader>
struct Wide<Shifted<Reader>> : Wide<Reader> {};

template <class Reader>
const Reader& base_reader(const Reader& r) {
  return r;
}
template <class Reader>
const Reader& base_reader(const Shifted<Reader>& r) {
  return r.reader;
}
template <class Reader>
int reader_shift(const Reader&) {
  return 0;
}
template <class Reader>
int reader_shift(const Shifted<Reader>& r) {
  return r.shift;
}

// Texel indices must fit int32 lanes.
template <class Reader>
bool wide_ok(const Reader& r) {
  constexpr std::int64_t kLanes = std::int64_t(1) << 31;
  if constexpr (requires { r.mask; })  // one tile
    return (r.mask + 1) * r.stride < kLanes && r.w < kLanes && r.h < kLanes;
  else if constexpr (requires { r.wmask; })  // a periodic map
    return (r.wmask + 1) * (r.hmask + 1) < kLanes;
  else
    return r.w * r.h < kLanes;
}

// Eight columns' positions x0 + k dx: columns k, k+2, k+4, k+6 in `even`, k+1, k+3, ... in `odd`,
// so that the high halves of the two (the integer parts, x >> 32) interleave into eight lanes in
// column order. Stepped by 8 dx: the scalar loop's x0 + k dx exactly (int64, no overflow).
struct WidePositions {
  __m256i even, odd, step;
  [[gnu::target("avx2")]] WidePositions(std::int64_t x0, std::int64_t dx, int k) {
    const std::int64_t x = x0 + std::int64_t(k) * dx;
    even = _mm256_setr_epi64x(x, x + 2 * dx, x + 4 * dx, x + 6 * dx);
    odd = _mm256_add_epi64(even, _mm256_set1_epi64x(dx));
    step = _mm256_set1_epi64x(8 * dx);
  }
  [[gnu::target("avx2")]] __m256i integer_parts() const {
    return _mm256_blend_epi32(_mm256_srli_epi64(even, 32), odd, 0xAA);
  }
  [[gnu::target("avx2")]] void next() {
    even = _mm256_add_epi64(even, step);
    odd = _mm256_add_epi64(odd, step);
  }
};

// top_row() of four lanes: ceil(max(min(edge, empty), 0)) (min returns empty for a NaN edge).
[[gnu::target("avx2")]] inline __m128i wide_top_row(__m256d a, __m256d b, __m128 code, __m128i empty) {
  const __m256d edge = _mm256_add_pd(a, _mm256_mul_pd(b, _mm256_cvtps_pd(code)));
  const __m256d below = _mm256_max_pd(_mm256_min_pd(edge, _mm256_cvtepi32_pd(empty)), _mm256_setzero_pd());
  return _mm256_cvttpd_epi32(_mm256_ceil_pd(below));
}

// Columns [k0, k1) in groups of eight; returns the first column not done (the scalar loop takes
// the rest). `open` counts the columns not yet full.
template <class Reader>
[[gnu::target("avx2")]] int sweep_line_avx2(const Reader& shifted, const Projection p, double d, int k0, int k1, int s0,
                                            int* ybuf, int& open, StripWriter out) {
  const auto& r = base_reader(shifted);
  const int first = k0 - reader_shift(shifted);  // the reader's sample of column k0
  WidePositions x(r.line.x0, r.line.dx, first), y(r.line.y0, r.line.dy, first);
  const float* codes = &r.texels[0].code;  // a texel's code, 8 bytes apart
  const __m256d a = _mm256_set1_pd(p.a), b = _mm256_set1_pd(p.b);
  int k = k0;
  for (; k + 8 <= k1; k += 8, x.next(), y.next()) {
    const __m256i index = wide_index(r, x.integer_parts(), y.integer_parts());  // read
    const __m256 code = _mm256_i32gather_ps(codes, index, 8);
    const __m256i empty = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(ybuf + k));
    const __m256i top =  // project
        _mm256_setr_m128i(wide_top_row(a, b, _mm256_castps256_ps128(code), _mm256_castsi256_si128(empty)),
                          wide_top_row(a, b, _mm256_extractf128_ps(code, 1), _mm256_extracti128_si256(empty, 1)));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(ybuf + k), top);  // raise the y-buffer
    const __m256i draws = _mm256_cmpgt_epi32(empty, top);
    const __m256i fills = _mm256_and_si256(draws, _mm256_cmpeq_epi32(top, _mm256_setzero_si256()));
    open -= __builtin_popcount(unsigned(_mm256_movemask_ps(_mm256_castsi256_ps(fills))));
    if (unsigned draw = unsigned(_mm256_movemask_ps(_mm256_castsi256_ps(draws)))) {  // draw the spans
      alignas(32) int tv[8], ev[8], iv[8];
      _mm256_store_si256(reinterpret_cast<__m256i*>(tv), top);
      _mm256_store_si256(reinterpret_cast<__m256i*>(ev), empty);
      _mm256_store_si256(reinterpret_cast<__m256i*>(iv), index);
      for (; draw; draw &= draw - 1) {
        const int c = __builtin_ctz(draw);
        out.span(s0 + k + c, tv[c], ev[c], r.texels[iv[c]].color, d);
      }
    }
  }
  return k;
}

#endif

}  // namespace voxel
