#pragma once
// Hillshading as gdaldem computes it (GDAL 3.6 gdaldem_lib.cpp formulas, but with an exact square
// root), so that `--color shade` equals `gdaldem hillshade` within rounding on interior samples.
// Output values are gdaldem's scale: 1 + 254 * cos(incidence) in [1, 255] (1 where the sun is
// behind the slope). Border samples use the neighbours extrapolated linearly (a plane continues),
// or wrapped ones for a periodic map; gdaldem leaves borders as nodata unless -compute_edges.
// Nodata (NaN) is never read as a height: a NaN centre gives NaN; a NaN neighbour is replaced by
// the plane through the centre and the opposite neighbour (or the centre's height). Cast shadows
// ignore nodata (it never occludes).
//
// Heights in metres, cell sizes in metres (> 0, x east, y south), azimuth in degrees clockwise
// from grid north, altitude in degrees above the horizon, z the vertical factor (> 0).
#include "grid.hpp"
#include "voxel/ingest/ingest.hpp"

namespace voxel::ingest_detail {

struct ShadeParams {
  HillshadeAlgorithm algorithm = HillshadeAlgorithm::horn;
  double azimuth = 315, altitude = 45, z = 1;
  bool periodic_x = false, periodic_y = false;  // wrap that axis (else: extrapolate / leave the map)
};

Raster<float> hillshade(const Raster<float>& z, double dx_m, double dy_m, const ShadeParams& p);

// Cast shadows: a sample is in shadow when the heightfield (times p.z) rises above the straight
// line from it towards the sun. March in steps of one cell along the sun azimuth with bilinear
// heights, up to where the line clears the highest sample. Returns 1 for shadowed samples.
Raster<std::uint8_t> cast_shadows(const Raster<float>& z, double dx_m, double dy_m, const ShadeParams& p);

}  // namespace voxel::ingest_detail
