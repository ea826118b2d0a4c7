#pragma once
// Height codes: metres = offset + scale * code, code in [first, 2^bits - 1]. Without nodata,
// first = 0, offset = the real minimum, scale = (max - min) / (2^bits - 1), so min maps to code 0
// and max to the top code. With nodata, code 0 is the nodata code (elevation.nodata_code) and the
// valid heights use codes 1 .. 2^bits - 1: scale = (max - min) / (2^bits - 2), offset = min - scale
// (code 0 would decode to just below the minimum: a reader that ignores nodata_code sees a floor
// under the terrain, never a wall). Rounding to the nearest code errs by at most scale / 2 (plus
// float rounding of the input, ~1e-7 relative). A flat DEM (max == min) gets scale 1.
#include <cmath>
#include <cstdint>

#include "round_half_away.hpp"

namespace voxel::ingest_detail {

struct Quantizer {
  int bits = 16;
  double scale = 1, offset = 0;
  bool nodata = false;  // code 0 is reserved for nodata (NaN heights)
  int top() const { return (1 << bits) - 1; }
  int first() const { return nodata ? 1 : 0; }
  static Quantizer from_range(int bits, double min_m, double max_m, bool nodata = false) {
    Quantizer q;
    q.bits = bits;
    q.nodata = nodata;
    const int steps = (1 << bits) - 1 - q.first();
    q.scale = max_m > min_m ? (max_m - min_m) / double(steps) : 1.0;
    q.offset = min_m - q.first() * q.scale;
    return q;
  }
  // NaN (nodata) gives code 0. Clamped before rounding, which gives round-then-clamp's code (the
  // bounds are whole numbers) and keeps round_half_away's argument in range.
  std::uint16_t code(double metres) const {
    if (std::isnan(metres)) return 0;
    const double c = (metres - offset) / scale;
    return std::uint16_t(c < first() ? first() : c > top() ? top() : round_half_away(c));
  }
  double metres(std::uint16_t code) const { return offset + scale * code; }
};

}  // namespace voxel::ingest_detail
