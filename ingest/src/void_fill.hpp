#pragma once
// Distance-limited void filling (--fill-distance N), one strip at a time.
//
// A void (NaN) sample is filled when the nearest valid sample is at most N samples away
// (Euclidean distance between sample centres, computed exactly by a distance transform:
// per column the nearest valid row, then Felzenszwalb & Huttenlocher's lower envelope per row).
// Its value is the inverse-distance-weighted mean (power 2, as GDALFillNodata) of the first valid
// sample met on each of 8 rays (the axes and diagonals) within N samples, or, when no ray meets
// one, the value of the nearest valid sample. Voids farther than N stay NaN (nodata). Only
// original valid samples are sources (filled values never feed other fills), so the result does
// not depend on the strip height. N = 0 fills nothing.
#include <cstdint>

#include "grid.hpp"

namespace voxel::ingest_detail {

// `window` holds grid rows [wa, wa + window.height) with NaN voids; it must include N rows above
// and below [y0, y1) where the grid has them (fewer at the grid's top and bottom edges).
// Returns rows [y0, y1) filled; `filled` is raised by the number of samples filled.
Raster<float> fill_rows(const Raster<float>& window, int wa, int y0, int y1, int max_distance, std::int64_t& filled);

}  // namespace voxel::ingest_detail
