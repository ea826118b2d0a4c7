#pragma once
// Makes a map tile seamlessly (periodic): for each row, the jump across the wrap (last sample to
// first) is compared with the slope just inside both edges; the excess is removed by a linear
// ramp spread over a border band of `band` samples on each side (half from each side). Then the
// same for columns. The correction is smooth (its second difference is excess / band), so the
// seam ends up no rougher than the interior. Applied to heights (and to imagery channels).
#include "grid.hpp"

namespace voxel::ingest_detail {

int periodic_band(int width, int height);  // max(4, min(w, h) / 16), at most half the side
void make_periodic(Raster<float>& z, int band);
void make_periodic(RgbRaster& rgb, int band);

}  // namespace voxel::ingest_detail
