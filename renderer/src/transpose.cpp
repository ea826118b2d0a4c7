#include "transpose.hpp"

#include <bit>
#include <cstring>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace voxel {

static_assert(std::endian::native == std::endian::little);

// Four rows at a time: each column gives four adjacent words, each written as 4 bytes at its pixel
// (the 4th byte is overwritten by the next pixel's write); a row's last pixel is written byte by
// byte, since the byte after it belongs to another strip or lies past the image.
void transpose_to_rgb_portable(const Pixel* px, std::size_t rows, int columns, int h, std::uint8_t* out,
                               std::size_t stride) {
  int r = 0;
  for (; r + 4 <= h; r += 4) {
    std::uint8_t* o = out + r * stride;
    const Pixel* p = px + r;
    for (int k = 0; k + 1 < columns; ++k, o += 3, p += rows) {
      std::memcpy(o, p, 4);
      std::memcpy(o + stride, p + 1, 4);
      std::memcpy(o + 2 * stride, p + 2, 4);
      std::memcpy(o + 3 * stride, p + 3, 4);
    }
    for (int a = 0; a < 4; ++a) std::memcpy(o + a * stride, p + a, 3);
  }
  for (; r < h; ++r) {
    std::uint8_t* o = out + r * stride;
    const Pixel* p = px + r;
    for (int k = 0; k < columns; ++k, o += 3, p += rows) std::memcpy(o, p, 3);
  }
}

#if defined(__x86_64__)
namespace {

// 4 x 4 blocks: four 16-byte column loads, a 4 x 4 transpose of 32-bit words in registers, and per
// row one shuffle dropping each word's 4th byte and one 16-byte store (12 bytes of the block, 4
// that the next block overwrites). Blocks stop where that store would reach past the strip's own
// last pixel; the rest goes the portable way.
[[gnu::target("ssse3")]] void transpose_ssse3(const Pixel* px, std::size_t rows, int columns, int h, std::uint8_t* out,
                                              std::size_t stride) {
  const __m128i pack = _mm_setr_epi8(0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, -1, -1, -1, -1);
  // A block at column k stores bytes [3k, 3k + 16): inside the strip while 3k + 16 <= 3 columns.
  const int blocks = columns >= 6 ? (3 * columns - 16) / 12 + 1 : 0;
  const int simd_columns = 4 * blocks;
  const int simd_rows = h & ~3;
  for (int r = 0; r < simd_rows; r += 4) {
    std::uint8_t* o = out + r * stride;
    const Pixel* p = px + r;
    for (int k = 0; k < simd_columns; k += 4, o += 12, p += 4 * rows) {
      const __m128i a = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
      const __m128i b = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + rows));
      const __m128i c = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 2 * rows));
      const __m128i d = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 3 * rows));
      const __m128i ab_lo = _mm_unpacklo_epi32(a, b), cd_lo = _mm_unpacklo_epi32(c, d);
      const __m128i ab_hi = _mm_unpackhi_epi32(a, b), cd_hi = _mm_unpackhi_epi32(c, d);
      _mm_storeu_si128(reinterpret_cast<__m128i*>(o), _mm_shuffle_epi8(_mm_unpacklo_epi64(ab_lo, cd_lo), pack));
      _mm_storeu_si128(reinterpret_cast<__m128i*>(o + stride),
                       _mm_shuffle_epi8(_mm_unpackhi_epi64(ab_lo, cd_lo), pack));
      _mm_storeu_si128(reinterpret_cast<__m128i*>(o + 2 * stride),
                       _mm_shuffle_epi8(_mm_unpacklo_epi64(ab_hi, cd_hi), pack));
      _mm_storeu_si128(reinterpret_cast<__m128i*>(o + 3 * stride),
                       _mm_shuffle_epi8(_mm_unpackhi_epi64(ab_hi, cd_hi), pack));
    }
  }
  // The columns right of the blocks (all rows), then the rows below them (h not a multiple of 4).
  if (simd_columns < columns)
    transpose_to_rgb_portable(px + simd_columns * rows, rows, columns - simd_columns, simd_rows, out + 3 * simd_columns,
                              stride);
  if (simd_rows < h)
    transpose_to_rgb_portable(px + simd_rows, rows, columns, h - simd_rows, out + simd_rows * stride, stride);
}

}  // namespace
#endif

void transpose_to_rgb(const Pixel* px, std::size_t rows, int columns, int h, std::uint8_t* out, std::size_t stride) {
#if defined(__x86_64__)
  static const bool ssse3 = __builtin_cpu_supports("ssse3");
  if (ssse3) return transpose_ssse3(px, rows, columns, h, out, stride);
#endif
  transpose_to_rgb_portable(px, rows, columns, h, out, stride);
}

}  // namespace voxel
