#pragma once
// Makes a map tile seamlessly (periodic): for each row, the jump across the wrap (last sample to
// first) beyond the slope at the edges, and the mismatch of the two edge slopes, are removed by a
// smooth correction spread over a border band of `band` samples on each side (periodic.cpp gives
// the exact shape). Then the same for columns. The correction's curvature is about
// 1.5 * jump / band^2 inside the band, zero at the seam, so with a band of a quarter of the map
// the seam ends up no rougher than the interior. Applied to heights and to imagery channels.
#include "grid.hpp"

namespace voxel::ingest_detail {

int periodic_band(int width, int height);  // max(4, min(w, h) / 4), at most half the side
void make_periodic(Raster<float>& z, int band);
void make_periodic(RgbRaster& rgb, int band);

}  // namespace voxel::ingest_detail
