#pragma once
// The DEM on its ingest grid, materialised once as an uncompressed tiled Float32 GeoTIFF in a
// work folder (so a warped grid is computed once and later passes read it cheaply), with voids
// (nodata, NaN, masked) stored as NaN, counted, and filled in place on disk by GDALFillNodata
// (inverse-distance interpolation from the void's rim, search distance = the whole grid, no
// smoothing; its working buffers are GeoTIFFs in the work folder too). Read back in windows of
// rows. Memory: O(width) per call plus what the caller asks for, plus GDAL's block cache.
#include <cstdint>
#include <string>

#include "dem_reader.hpp"
#include "grid.hpp"

namespace voxel::ingest_detail {

class WorkDem {
 public:
  // Copies `src` (in strips of `strip_rows`) to `work_dir`/dem.tif. Throws Error(dem_path) when
  // every sample is void or reading fails.
  WorkDem(const DemSource& src, const std::string& work_dir, const std::string& dem_path, int strip_rows);
  int width() const { return width_; }
  int height() const { return height_; }
  std::int64_t voids() const { return voids_; }
  // Fills the voids (no-op without voids).
  void fill_voids();
  // Rows [y0, y1) as metres; with wrap, indices outside [0, height) wrap around (periodic maps),
  // without they must be inside. Any sample still void after filling reads as the valid mean.
  Raster<float> rows(int y0, int y1, bool wrap) const;

 private:
  DatasetPtr ds_;
  std::string path_, dem_path_;
  int width_ = 0, height_ = 0;
  std::int64_t voids_ = 0;
  double valid_mean_ = 0;
};

}  // namespace voxel::ingest_detail
