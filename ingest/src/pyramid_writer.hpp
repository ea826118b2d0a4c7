#pragma once
// Streams rows of level 0 into tiles of every level: each level buffers at most one tile row
// (plus one odd row awaiting its pair), writes it when complete, and passes its 2 x 2
// downsampled rows (pyramid.hpp) to the next level. Pushes of exactly a tile row (ingest's strips)
// are written and sent down from the pushed rows themselves, without a copy; coarser levels
// collect under one tile row of their (halved) width each: under tile_size * width samples
// over all levels together, whatever the height.
#include <vector>

#include "grid.hpp"
#include "quantize.hpp"
#include "voxel/ingest/dataset_writer.hpp"
#include "voxel/ingest/ingest.hpp"

namespace voxel::ingest_detail {

// Which part of the pyramid one writer builds (a partitioned ingest, partition.hpp, splits it):
// rows from level-0 row first_row0 (a multiple of tile x 2^last) on; levels up to `last`, the rows
// level `last` would pass down kept as the tail; tiles of levels from first_written on.
struct PyramidSpan {
  int first_row0 = 0;
  int last = 1 << 30;
  int first_written = 0;
};

class PyramidWriter {
 public:
  PyramidWriter(DatasetWriter& writer, const Manifest& m, const Quantizer& q, LodHeight mode, PyramidSpan span = {});
  // Appends the next rows of level 0 (full width, in order from the top).
  void push_level0(Raster<float> z, RgbRaster rgb);
  // Appends the next rows of `level` (a finish pushes the parts' tails into level span.last).
  void push_level(int level, Raster<float> z, RgbRaster rgb) { push(level, std::move(z), std::move(rgb)); }
  int tiles() const { return tiles_; }
  double max_error_level0() const { return error0_; }
  // The rows of level span.last that go down to the next level (empty when it is the top one).
  const Raster<float>& tail_z() const { return tail_z_; }
  const RgbRaster& tail_rgb() const { return tail_rgb_; }

 private:
  struct Level {
    int width = 0, height = 0;
    int rows_done = 0;  // rows already written as tiles
    Raster<float> tz;   // rows not yet written as tiles
    RgbRaster trgb;
    int rows_downsampled = 0;  // rows already passed down (as pairs)
    Raster<float> dz;          // rows not yet downsampled
    RgbRaster drgb;
  };
  void push(int k, Raster<float> z, RgbRaster rgb);
  void write_tiles(Level& l, int k, const Raster<float>& z, const RgbRaster& rgb);
  DatasetWriter& writer_;
  Manifest m_;
  Quantizer q_;
  LodHeight mode_;
  PyramidSpan span_;
  std::vector<Level> levels_;
  Raster<float> tail_z_;
  RgbRaster tail_rgb_;
  int tiles_ = 0;
  double error0_ = 0, error_ = 0;
};

}  // namespace voxel::ingest_detail
