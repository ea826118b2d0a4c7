#pragma once
// One pyramid step, by the renderer's rule (voxel/render/pyramid_rule.hpp, shared with the
// map-pair pyramid): level k+1 has ceil(w / 2) x ceil(h / 2) samples, each from the 2 x 2 (at odd
// edges 2 x 1, 1 x 2 or 1 x 1) samples of level k it covers. Nodata (NaN heights) is kept: a
// coarse sample is nodata only when all its children are; otherwise its height is the mean or,
// with LodHeight::max, the maximum of the valid children, and its colour the area mean (per
// channel, rounded) of the valid children. Heights stay in float metres so each level is
// quantised once (error <= scale / 2 at every level).
#include "grid.hpp"
#include "voxel/ingest/ingest.hpp"

namespace voxel::ingest_detail {

Raster<float> downsample(const Raster<float>& z, LodHeight mode);
// z: the same rows' heights, whose NaN marks the children left out of the colour mean.
RgbRaster downsample(const RgbRaster& rgb, const Raster<float>& z);

}  // namespace voxel::ingest_detail
