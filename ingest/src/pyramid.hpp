#pragma once
// One pyramid step: level k+1 has ceil(w / 2) x ceil(h / 2) samples; each is the mean (colour:
// area mean per channel, rounded) or, for heights with LodHeight::max, the maximum of the 2 x 2
// (at odd edges 2 x 1, 1 x 2 or 1 x 1) samples of level k it covers. Heights stay in float metres
// so each level is quantised once (error <= scale / 2 at every level).
#include "grid.hpp"
#include "voxel/ingest/ingest.hpp"

namespace voxel::ingest_detail {

Raster<float> downsample(const Raster<float>& z, LodHeight mode);
RgbRaster downsample(const RgbRaster& rgb);

}  // namespace voxel::ingest_detail
