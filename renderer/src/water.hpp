#pragma once
// The water colour at a depth below the surface (issue 10), shared by the sweep's packed texels
// and the reference so both shade water alike: colour * (0.4 + 0.6 exp(-depth / 30 m)), i.e.
// full colour at the shore, 70 % at 30 m, tending to 40 % in deep water. Unknown depth (nodata
// marked as sea): the full colour.
#include <algorithm>
#include <cmath>

#include "voxel/core/image.hpp"

namespace voxel {

inline double water_shade(double depth_m) { return 0.4 + 0.6 * std::exp(-std::max(0.0, depth_m) / 30.0); }

inline Rgb water_color(Rgb water, double depth_m) {
  const double f = water_shade(depth_m);
  auto ch = [f](std::uint8_t c) { return std::uint8_t(std::lround(c * f)); };
  return {ch(water.r), ch(water.g), ch(water.b)};
}

}  // namespace voxel
