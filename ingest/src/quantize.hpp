#pragma once
// Height codes: metres = offset + scale * code, code in [0, 2^bits - 1]. offset = the real minimum,
// scale = (max - min) / (2^bits - 1), so min maps to code 0 and max to the top code and rounding to
// the nearest code errs by at most scale / 2 (plus float rounding of the input, ~1e-7 relative).
// A flat DEM (max == min) gets scale 1 and every code 0 (error 0).
#include <cmath>
#include <cstdint>

namespace voxel::ingest_detail {

struct Quantizer {
  int bits = 16;
  double scale = 1, offset = 0;
  int top() const { return (1 << bits) - 1; }
  static Quantizer from_range(int bits, double min_m, double max_m) {
    Quantizer q;
    q.bits = bits;
    q.offset = min_m;
    q.scale = max_m > min_m ? (max_m - min_m) / double((1 << bits) - 1) : 1.0;
    return q;
  }
  std::uint16_t code(double metres) const {
    const double c = std::round((metres - offset) / scale);
    return std::uint16_t(c < 0 ? 0 : c > top() ? top() : c);
  }
  double metres(std::uint16_t code) const { return offset + scale * code; }
};

}  // namespace voxel::ingest_detail
