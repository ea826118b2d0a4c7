#pragma once
// Imagery reprojected and resampled (bilinear, GDAL's warper) onto the DEM's ingest grid.
// RGB(A) rasters use bands 1-3 (and an alpha band when one is marked so); a single grey band is
// used for R, G and B; palette rasters are expanded to RGBA. Several files: later ones win where
// they cover. Source nodata values are honoured (not painted).
#include <string>
#include <vector>

#include "grid.hpp"

namespace voxel::ingest_detail {

struct Imagery {
  RgbRaster rgb;
  Raster<std::uint8_t> alpha;  // 255 fully covered by imagery, 0 not covered
};

// The imagery on rows [y0, y1) of `grid`. Throws Error(path, ...) for a file that is not a raster
// or has no georeferencing; Error("--imagery", ...) when the DEM itself has no CRS.
Imagery warp_imagery(const std::vector<std::string>& paths, const Grid& grid, int y0, int y1);

// Throws Error(path, "does not overlap the DEM") for the first file that covers no sample of a
// coarse version of `grid` (at most 512 samples on its longer side).
void check_imagery_overlap(const std::vector<std::string>& paths, const Grid& grid);

}  // namespace voxel::ingest_detail
