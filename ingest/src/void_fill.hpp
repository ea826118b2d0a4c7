#pragma once
// Fills voids (NaN samples) of the DEM with GDALFillNodata (inverse-distance interpolation from
// the void's edge, search distance = the whole grid, no smoothing) and returns how many were filled.
// Any sample GDAL leaves unfilled (cannot happen with an unbounded search, kept as a guard) gets the
// mean of the valid samples.
#include <cstdint>

#include "grid.hpp"

namespace voxel::ingest_detail {

std::int64_t fill_voids(Raster<float>& z);

}  // namespace voxel::ingest_detail
