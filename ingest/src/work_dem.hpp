#pragma once
// The DEM on its ingest grid, materialised once as a raw row-major float32 file in a work folder
// (so a warped grid is computed once and later passes read it cheaply; plain pread/pwrite, no
// GDAL block cache: the GeoTIFF it replaced cost ~10 % of the CPU time on wide DEMs). Voids
// (nodata, NaN, masked) are counted and, in the same single pass over the source, filled when
// they lie within --fill-distance samples of valid data (void_fill.hpp); the rest are stored as
// NaN: nodata, which every later pass keeps. Read back in windows of rows.
// Two passes: the copy (one read of the source, marking the voids), then, when valid data
// encloses any void, the fill over the copy (void_fill.hpp), rewriting the strips it changes.
// Memory: one bit per sample for the enclosure test (enclosed_voids.hpp), plus
// (strip + 4 x fill distance) rows x width x ~20 bytes for the fill, plus GDAL's block cache.
#include <sys/types.h>
#include <cstdint>
#include <string>

#include "dem_reader.hpp"
#include "grid.hpp"

namespace voxel::ingest_detail {

class WorkDem {
 public:
  // Copies `src` (in strips of `strip_rows`) to `work_dir`/dem.f32, filling the voids that valid
  // data encloses within fill_distance samples (>= 0) of valid data; `periodic`: the map's sides
  // wrap, so no void touches an edge (all are enclosed). Throws Error(dem_path) when every sample is
  // void or reading fails, Error(work_dir) when the work raster cannot be written.
  WorkDem(const DemSource& src, const std::string& work_dir, const std::string& dem_path, int strip_rows,
          int fill_distance, bool periodic);
  ~WorkDem();
  WorkDem(const WorkDem&) = delete;
  WorkDem& operator=(const WorkDem&) = delete;
  int width() const { return width_; }
  int height() const { return height_; }
  std::int64_t voids() const { return voids_; }             // void samples on the ingest grid, before filling
  std::int64_t enclosed() const { return enclosed_; }       // of which valid data encloses (0 when not filling)
  std::int64_t filled() const { return filled_; }           // of which filled
  std::int64_t nodata() const { return voids_ - filled_; }  // left as NaN
  // Range of the valid (original and filled) heights, metres.
  double min_m() const { return min_; }
  double max_m() const { return max_; }
  // Rows [y0, y1) as metres, NaN where nodata; with wrap, indices outside [0, height) wrap
  // around (periodic maps), without they must be inside.
  Raster<float> rows(int y0, int y1, bool wrap) const;

 private:
  // Appends source rows [y0, y1) to `win`, voids as NaN (counted).
  void read_source(const DemSource& src, int y0, int y1, Raster<float>& win);
  void write_all(const void* data, std::size_t bytes, off_t at);
  int fd_ = -1;
  std::string path_, dir_, dem_path_;
  int width_ = 0, height_ = 0;
  std::int64_t voids_ = 0, enclosed_ = 0, filled_ = 0;
  double min_ = 1e300, max_ = -1e300;
};

}  // namespace voxel::ingest_detail
