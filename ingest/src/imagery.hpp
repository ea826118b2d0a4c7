#pragma once
// Imagery reprojected and resampled (GDAL's warper; bilinear unless --resampling) onto the DEM's
// ingest grid, as 8-bit RGB: the bands and the stretch of imagery_bands.hpp. Several files: later
// ones win where they cover. Source nodata values are honoured (not painted).
#include <string>
#include <vector>

#include "grid.hpp"
#include "imagery_bands.hpp"

namespace voxel::ingest_detail {

struct ImageryOptions {
  std::vector<int> bands;               // --bands: empty for automatic (imagery_bands.hpp)
  Stretch stretch;                      // --stretch
  std::string resampling = "bilinear";  // a gdalwarp -r kernel name
  std::vector<BandPlan> plans;          // per file, from plan_imagery; empty: planned on each warp
};

// Plans every file's bands and stretch once (the stretch reads every pixel of its bands) into
// options.plans. Throws Error(path, ...) for a file that is not a raster, Error("--bands", ...).
void plan_imagery(const std::vector<std::string>& paths, ImageryOptions& options);

struct Imagery {
  RgbRaster rgb;
  Raster<std::uint8_t> alpha;  // 255 fully covered by imagery, 0 not covered
};

// The imagery on rows [y0, y1) of `grid`. Throws Error(path, ...) for a file that is not a raster
// or has no georeferencing; Error("--imagery", ...) when the DEM itself has no CRS.
// Error("--bands", ...) when a file has fewer bands than asked for.
Imagery warp_imagery(const std::vector<std::string>& paths, const Grid& grid, int y0, int y1,
                     const ImageryOptions& options = {});

// Throws Error(path, "does not overlap the DEM") for the first file that covers no sample of a
// coarse version of `grid` (at most 512 samples on its longer side).
void check_imagery_overlap(const std::vector<std::string>& paths, const Grid& grid, const ImageryOptions& options = {});

}  // namespace voxel::ingest_detail
