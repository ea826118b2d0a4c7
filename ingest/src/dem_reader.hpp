#pragma once
// Opens the DEM and decides its ingest grid: kept, or warped (GDAL's warper, bilinear, as a
// virtual dataset computed on read) to UTM / a target CRS / a resolution (--resolution
// dem|imagery|METRES, grid_resolution.hpp; heights cubic on a grid finer than the DEM's). No pixel is read here.
#include <memory>

#include "gdal_util.hpp"
#include "grid.hpp"
#include "grid_resolution.hpp"
#include "vertical_unit.hpp"
#include "voxel/ingest/ingest.hpp"

namespace voxel::ingest_detail {

struct DemSource {
  std::unique_ptr<GdalConfigScope>
      config;         // --config options, set while the ingest reads (first: outlives the datasets)
  DatasetPtr source;  // the file (declared first: destroyed after the views that read it)
  DatasetPtr band1;   // a virtual view of its first band alone when it has more, or null
  DatasetPtr warped;  // virtual warped dataset over the above (--resampling kernel), or null when the grid is kept
  GDALDatasetH dataset() const { return warped ? warped.get() : band1 ? band1.get() : source.get(); }
  Grid grid;
  nlohmann::json georef;      // how the grid was obtained
  GridResolution resolution;  // whose cell size the grid has (--resolution)
  VerticalUnit unit;          // the heights' unit (--z-unit, band UnitType, vertical CRS, or metres)
  // Source value v is band_offset + band_scale * v metres: the band's own scale/offset times the
  // unit's factor (so also set when only the unit is not metres).
  bool has_scale_offset = false;
  double band_scale = 1, band_offset = 0;
};

// Throws Error naming the DEM path or the option (--target-crs, --resolution, --cell-size,
// --z-unit, --config). Sets options.gdal_config for the life of the DemSource.
DemSource open_dem(const IngestOptions& options);

// The manifest keys the DEM's reading decides, merged into `extra` (whose "crs" may be set):
// elevation.source_unit, unit_factor, unit_from (docs/design.md), and for a compound CRS
// crs.horizontal_epsg and crs.vertical_epsg.
void add_dem_keys(const DemSource& dem, nlohmann::json& extra);

// gdalwarp's -r name of a resampling kernel ("near", "bilinear", "cubic", "lanczos").
const char* resampling_name(Resampling r);

// EPSG code of the WGS 84 UTM zone (or UPS) of a point, chosen by GeographicLib's
// UTMUPS::StandardZone (which includes the Norway/Svalbard exceptions). lat in [-90, 90].
int utm_epsg_for(double lon, double lat);

}  // namespace voxel::ingest_detail
