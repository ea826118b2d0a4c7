#pragma once
// std::round / std::lround (halves away from zero) inline: without SSE4.1 (the default x86-64
// target) both are libm calls, and the colour and tile passes call them several times a sample.
// Exact for |x| < 2^52: x - trunc(x) is exact there (Sterbenz), so the comparison with 0.5 is too.
#include <cstdint>

namespace voxel::ingest_detail {

// x must be finite with |x| < 2^52 (callers clamp first).
inline std::int64_t round_half_away(double x) {
  const auto i = std::int64_t(x);  // towards zero
  const double f = x - double(i);
  // Comparisons as 0/1, not branches: f is as often above a half as below it, so a branch would
  // mispredict every other sample (what made the first version slower than lround's libm call).
  return i + std::int64_t(f >= 0.5) - std::int64_t(f <= -0.5);
}

// std::clamp(std::lround(v), 0, 255) as a byte; NaN gives 0, as lround's LONG_MIN clamped does.
inline std::uint8_t round_to_byte(double v) { return !(v > 0) ? 0 : v >= 255 ? 255 : std::uint8_t(round_half_away(v)); }

}  // namespace voxel::ingest_detail
