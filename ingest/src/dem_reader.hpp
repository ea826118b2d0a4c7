#pragma once
// Opens the DEM, decides its ingest grid (kept, or warped to UTM / a target CRS / resolution with
// GDAL's warper) and reads it into memory with voids as NaN.
#include "grid.hpp"
#include "voxel/ingest.hpp"

namespace voxel::ingest_detail {

// Throws Error naming the DEM path or the option (--target-crs, --resolution, --cell-size).
Dem read_dem(const IngestOptions& options);

// EPSG code of the WGS 84 UTM zone (or UPS) of a point, chosen by GeographicLib's
// UTMUPS::StandardZone (which includes the Norway/Svalbard exceptions). lat in [-90, 90].
int utm_epsg_for(double lon, double lat);

}  // namespace voxel::ingest_detail
