#pragma once
// The colour map: base colour (imagery, a hypsometric tint or a relief ramp) multiplied by the
// shade and, with --ao, by the sky-view factor:
//   colour = base * shade' / 255 * svf, shade' = shade (gdaldem scale, [1, 255], 255 for
//   --hillshade none) halved in cast shadow. Nodata samples (NaN heights) are black.
// `shade` mode writes round(shade') as grey (R = G = B), comparable with `gdaldem hillshade`.
//
// The hypsometric tint is relative to the DEM's own range t = (h - min) / (max - min), linear
// between these stops (t: R G B): 0.00: 70 120 60 (lowland green), 0.30: 150 170 90,
// 0.60: 170 140 90 (brown), 0.85: 150 130 120 (rock), 1.00: 245 245 245 (snow).
#include <array>
#include <cstdint>

#include "grid.hpp"
#include "imagery.hpp"
#include "relief_colors.hpp"

namespace voxel::ingest_detail {

std::array<std::uint8_t, 3> tint(double t);  // t clamped to [0, 1]

enum class Base { tint, imagery, shade, relief };

// imagery may be null (then tint). Where imagery alpha < 255 it is blended with the tint (or the
// ramp). ramp: a resolved ramp, needed for Base::relief. svf: null without --ao.
RgbRaster colorize(const Raster<float>& z, const Raster<float>& shade, const Raster<std::uint8_t>* shadow,
                   const Imagery* imagery, Base base, double min_m, double max_m, const ReliefRamp* ramp = nullptr,
                   const Raster<float>* svf = nullptr);

}  // namespace voxel::ingest_detail
