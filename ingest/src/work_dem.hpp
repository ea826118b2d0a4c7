#pragma once
// The DEM on its ingest grid, materialised once as a raw row-major float32 file in a work folder
// (so a warped grid is computed once and later passes read it cheaply; plain pread/pwrite, no
// GDAL block cache: the GeoTIFF it replaced cost ~10 % of the CPU time on wide DEMs). Voids
// (nodata, NaN, masked) are counted and filled when valid data encloses them and they lie within
// --fill-distance samples of valid data (void_fill.hpp); the rest are stored as NaN: nodata, which
// every later pass keeps. Read back in windows of rows.
// Two passes: the copy (one read of the source, finding the enclosed voids in streaming passes,
// void_components.hpp), then, when valid data encloses any void, the fill over the copy,
// rewriting the strips it changes.
// A part of a partitioned ingest (partition.hpp) materialises only its rows [y_begin, y_end): it
// copies those rows plus the fill's halo from the source (the file is sparse: rows at their
// grid offsets) and takes the height range and the enclosed voids from its plan.
// Memory: (strip + 4 x fill distance) rows x width x ~20 bytes for the fill, plus GDAL's block
// cache; whatever the height.
#include <sys/types.h>
#include <cstdint>
#include <string>
#include <vector>

#include "dem_reader.hpp"
#include "grid.hpp"

namespace voxel::ingest_detail {

// What the plan of a partitioned ingest found, given to its parts.
struct WorkPlan {
  double min_m = 0, max_m = 0;  // the valid heights' range over the whole grid
  std::string runs_dir;         // the enclosed voids' runs (void_components.hpp); empty: none
};

struct WorkSpec {
  int strip_rows = 256;
  int fill_distance = 16;          // grid samples, >= 0
  bool periodic = false;           // the map's sides wrap, so no void touches an edge (all are enclosed)
  int y_begin = 0, y_end = -1;     // the rows to materialise (y_begin a multiple of strip_rows; -1: the height)
  std::string runs_dir;            // where the enclosed voids' runs are written (without `plan`)
  const WorkPlan* plan = nullptr;  // a part: the plan's range and enclosed voids, nothing found
  bool store = true;               // false (a plan): statistics and enclosed voids only, nothing filled
};

class WorkDem {
 public:
  // Copies `src` to `work_dir`/dem.f32, filling the voids as the header says. Throws Error(dem_path)
  // when every sample is void (a whole grid) or reading fails, Error(work_dir) when the work
  // raster cannot be written.
  WorkDem(const DemSource& src, const std::string& work_dir, const std::string& dem_path, const WorkSpec& spec);
  ~WorkDem();
  WorkDem(const WorkDem&) = delete;
  WorkDem& operator=(const WorkDem&) = delete;
  int width() const { return width_; }
  int height() const { return height_; }
  std::int64_t voids() const { return voids_in(0, height_); }    // void samples read, before filling
  std::int64_t enclosed() const { return enclosed_; }            // of which valid data encloses (whole grid)
  std::int64_t filled() const { return filled_in(0, height_); }  // of which filled
  std::int64_t nodata() const { return voids() - filled(); }     // left as NaN
  // The same for rows [y0, y1) (multiples of the strip, or the height).
  std::int64_t voids_in(int y0, int y1) const;
  std::int64_t filled_in(int y0, int y1) const;
  // Range of the valid (original and filled) heights, metres.
  double min_m() const { return min_; }
  double max_m() const { return max_; }
  // Rows [y0, y1) as metres, NaN where nodata; with wrap, indices outside [0, height) wrap
  // around (periodic maps), without they must be inside.
  Raster<float> rows(int y0, int y1, bool wrap) const;

 private:
  // Appends source rows [y0, y1) to `win` through `ds` (a handle of src's dataset), voids as NaN
  // (counted). Thread-safe for distinct strips and handles.
  void read_source(const DemSource& src, GDALDatasetH ds, int y0, int y1, Raster<float>& win);
  // A second handle of src's dataset for a second reader of the copy, into readers_ (left empty
  // when it cannot be opened); opened, read and closed on the same thread.
  bool second_reader_possible(const DemSource& src) const;
  void open_second_reader(const DemSource& src);
  std::vector<DatasetPtr> readers_;
  void write_all(const void* data, std::size_t bytes, off_t at);
  void fill_voids(const WorkSpec& spec, int halo, const std::string& runs_dir, int y_begin, int y_end);
  int fd_ = -1;
  std::string path_, dir_, dem_path_;
  int width_ = 0, height_ = 0, strip_ = 256;
  std::vector<std::int64_t> voids_, filled_;  // per strip
  std::int64_t enclosed_ = 0;
  double min_ = 1e300, max_ = -1e300;
};

}  // namespace voxel::ingest_detail
