// PNG row filters and the per-image choice (png_filter.hpp). The loops read only the unfiltered
// rows and write a distinct buffer, so each output byte is independent of the others and the
// compiler vectorises them.
#include "png_filter.hpp"

#include <algorithm>
#include <cstdlib>

namespace voxel::codec {

namespace {

// Paeth from byte bpp on: the predictor of a, b, c nearest to a + b - c (ties: a, then b), in 16-bit
// lanes written so that the compiler vectorises it (|p - a| = |b - c|, |p - b| = |a - c|,
// |p - c| = |(b - c) + (a - c)|).
void paeth_tail(const std::uint8_t* __restrict cur, const std::uint8_t* __restrict prev, std::size_t n, int bpp,
                std::uint8_t* __restrict out) {
  for (std::size_t i = std::size_t(bpp); i < n; ++i) {
    const std::int16_t a = cur[i - bpp], b = prev[i], c = prev[i - bpp];
    const std::int16_t d1 = std::int16_t(b - c), d2 = std::int16_t(a - c), d3 = std::int16_t(d1 + d2);
    const std::int16_t pa = d1 < 0 ? std::int16_t(-d1) : d1, pb = d2 < 0 ? std::int16_t(-d2) : d2,
                       pc = d3 < 0 ? std::int16_t(-d3) : d3;
    const std::int16_t bc = pb <= pc ? b : c;
    out[i] = std::uint8_t(cur[i] - (pa <= pb && pa <= pc ? a : bc));
  }
}

// The sum of |signed byte| of row `cur` filtered with f, without storing it.
std::uint64_t filtered_cost(PngFilter f, const std::uint8_t* cur, const std::uint8_t* prev, std::size_t n, int bpp,
                            std::uint8_t* scratch) {
  filter_row(f, cur, prev, n, bpp, scratch);
  std::uint64_t sum = 0;
  for (std::size_t i = 0; i < n; ++i) sum += std::uint64_t(std::abs(int(std::int8_t(scratch[i]))));
  return sum;
}

}  // namespace

void filter_row(PngFilter f, const std::uint8_t* __restrict cur, const std::uint8_t* __restrict prev, std::size_t n,
                int bpp, std::uint8_t* __restrict out) {
  const std::size_t k = std::min(std::size_t(bpp), n);  // the first pixel: a = c = 0
  switch (f) {
    case PngFilter::none:
      for (std::size_t i = 0; i < n; ++i) out[i] = cur[i];
      return;
    case PngFilter::sub:
      for (std::size_t i = 0; i < k; ++i) out[i] = cur[i];
      for (std::size_t i = k; i < n; ++i) out[i] = std::uint8_t(cur[i] - cur[i - bpp]);
      return;
    case PngFilter::up:
      if (!prev) return filter_row(PngFilter::none, cur, prev, n, bpp, out);
      for (std::size_t i = 0; i < n; ++i) out[i] = std::uint8_t(cur[i] - prev[i]);
      return;
    case PngFilter::average:
      if (!prev) {
        for (std::size_t i = 0; i < k; ++i) out[i] = cur[i];
        for (std::size_t i = k; i < n; ++i) out[i] = std::uint8_t(cur[i] - (cur[i - bpp] >> 1));
        return;
      }
      for (std::size_t i = 0; i < k; ++i) out[i] = std::uint8_t(cur[i] - (prev[i] >> 1));
      for (std::size_t i = k; i < n; ++i) out[i] = std::uint8_t(cur[i] - ((cur[i - bpp] + prev[i]) >> 1));
      return;
    case PngFilter::paeth:
      if (!prev) return filter_row(PngFilter::sub, cur, prev, n, bpp, out);         // b = c = 0: Paeth is a
      for (std::size_t i = 0; i < k; ++i) out[i] = std::uint8_t(cur[i] - prev[i]);  // a = c = 0: b
      if (n > k) paeth_tail(cur, prev, n, bpp, out);
      return;
  }
}

PngFilter choose_filter(const std::uint8_t* rows, std::size_t n, int h, int bpp, int step) {
  static constexpr PngFilter kAll[] = {PngFilter::none, PngFilter::sub, PngFilter::up, PngFilter::average,
                                       PngFilter::paeth};
  std::uint64_t cost[5] = {};
  std::uint8_t* scratch = static_cast<std::uint8_t*>(std::malloc(n ? n : 1));
  if (!scratch) return PngFilter::up;  // the choice only affects the size
  if (step < 1) step = 1;
  // Rows 1, 1 + step, ...: each with its row above, as the encoder will filter it.
  for (int r = h > 1 ? 1 : 0; r < h; r += step) {
    const std::uint8_t* cur = rows + std::size_t(r) * n;
    const std::uint8_t* prev = r > 0 ? cur - n : nullptr;
    for (int f = 0; f < 5; ++f) cost[f] += filtered_cost(kAll[f], cur, prev, n, bpp, scratch);
  }
  std::free(scratch);
  int best = 0;
  for (int f = 1; f < 5; ++f)
    if (cost[f] < cost[best]) best = f;
  return kAll[best];
}

}  // namespace voxel::codec
