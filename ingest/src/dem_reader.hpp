#pragma once
// Opens the DEM and decides its ingest grid: kept, or warped (GDAL's warper, bilinear, as a
// virtual dataset computed on read) to UTM / a target CRS / a resolution. No pixel is read here.
#include "gdal_util.hpp"
#include "grid.hpp"
#include "voxel/ingest/ingest.hpp"

namespace voxel::ingest_detail {

struct DemSource {
  DatasetPtr source;  // the file (declared first: destroyed after the views that read it)
  DatasetPtr band1;   // a virtual view of its first band alone when it has more, or null
  DatasetPtr warped;  // virtual warped dataset over the above (--resampling kernel), or null when the grid is kept
  GDALDatasetH dataset() const { return warped ? warped.get() : band1 ? band1.get() : source.get(); }
  Grid grid;
  nlohmann::json georef;  // how the grid was obtained
  bool has_scale_offset = false;
  double band_scale = 1, band_offset = 0;  // the band's own scale/offset to metres
};

// Throws Error naming the DEM path or the option (--target-crs, --resolution, --cell-size).
DemSource open_dem(const IngestOptions& options);

// gdalwarp's -r name of a resampling kernel ("near", "bilinear", "cubic", "lanczos").
const char* resampling_name(Resampling r);

// EPSG code of the WGS 84 UTM zone (or UPS) of a point, chosen by GeographicLib's
// UTMUPS::StandardZone (which includes the Norway/Svalbard exceptions). lat in [-90, 90].
int utm_epsg_for(double lon, double lat);

}  // namespace voxel::ingest_detail
