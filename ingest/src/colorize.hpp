#pragma once
// The colour map: base colour (imagery, or a hypsometric tint) multiplied by the shade.
//   colour = base * shade' / 255, shade' = shade (gdaldem scale, [1, 255]) halved in cast shadow.
// `shade` mode writes round(shade') as grey (R = G = B), comparable with `gdaldem hillshade`.
//
// The hypsometric tint is relative to the DEM's own range t = (h - min) / (max - min), linear
// between these stops (t: R G B): 0.00: 70 120 60 (lowland green), 0.30: 150 170 90,
// 0.60: 170 140 90 (brown), 0.85: 150 130 120 (rock), 1.00: 245 245 245 (snow).
#include <array>
#include <cstdint>

#include "grid.hpp"
#include "imagery.hpp"

namespace voxel::ingest_detail {

std::array<std::uint8_t, 3> tint(double t);  // t clamped to [0, 1]

enum class Base { tint, imagery, shade };

// imagery may be null (then tint). Where imagery alpha < 255 it is blended with the tint.
RgbRaster colorize(const Raster<float>& z, const Raster<float>& shade, const Raster<std::uint8_t>* shadow,
                   const Imagery* imagery, Base base, double min_m, double max_m);

}  // namespace voxel::ingest_detail
