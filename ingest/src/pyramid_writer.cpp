#include "pyramid_writer.hpp"

#include <algorithm>
#include <cstring>

#include "dataset_output.hpp"
#include "pyramid.hpp"

namespace voxel::ingest_detail {

namespace {

void append(Raster<float>& dst, const Raster<float>& src) {
  if (dst.width == 0) dst.width = src.width;
  dst.v.insert(dst.v.end(), src.v.begin(), src.v.end());
  dst.height += src.height;
}
void append(RgbRaster& dst, const RgbRaster& src) {
  if (dst.width == 0) dst.width = src.width;
  dst.rgb.insert(dst.rgb.end(), src.rgb.begin(), src.rgb.end());
  dst.height += src.height;
}
// Removes and returns the first n rows.
Raster<float> take(Raster<float>& r, int n) {
  Raster<float> out(r.width, n);
  std::copy_n(r.v.begin(), out.v.size(), out.v.begin());
  r.v.erase(r.v.begin(), r.v.begin() + std::ptrdiff_t(out.v.size()));
  r.height -= n;
  return out;
}
RgbRaster take(RgbRaster& r, int n) {
  RgbRaster out(r.width, n);
  std::copy_n(r.rgb.begin(), out.rgb.size(), out.rgb.begin());
  r.rgb.erase(r.rgb.begin(), r.rgb.begin() + std::ptrdiff_t(out.rgb.size()));
  r.height -= n;
  return out;
}

}  // namespace

PyramidWriter::PyramidWriter(DatasetWriter& writer, const Manifest& m, const Quantizer& q, LodHeight mode,
                             PyramidSpan span)
    : writer_(writer), m_(m), q_(q), mode_(mode), span_(span) {
  const TerrainInfo info = m.info("");
  for (int k = 0; k < m.levels; ++k) {
    Level l;
    l.width = info.level_width(k);
    l.height = info.level_height(k);
    // first_row0 is a multiple of 2^k for every level this writer builds.
    l.rows_done = l.rows_downsampled = k <= span.last ? span.first_row0 >> k : 0;
    levels_.push_back(l);
  }
}

void PyramidWriter::push_level0(Raster<float> z, RgbRaster rgb) { push(0, std::move(z), std::move(rgb)); }

void PyramidWriter::push(int k, Raster<float> z, RgbRaster rgb) {
  Level& l = levels_[k];
  const int ts = m_.tile_size;
  const bool below_top = k + 1 < int(levels_.size());
  if (below_top && k == span_.last) {  // the next level is another writer's
    append(tail_z_, z);
    append(tail_rgb_, rgb);
  } else if (below_top) {
    append(l.dz, z);
    append(l.drgb, rgb);
  }
  if (k >= span_.first_written) {
    append(l.tz, z);
    append(l.trgb, rgb);
  }
  // Complete tile rows (or the last, shorter one) go to disk.
  while (l.tz.height >= ts || (l.tz.height > 0 && l.rows_done + l.tz.height == l.height)) {
    const int n = std::min(ts, l.tz.height);
    Raster<float> bz = take(l.tz, n);
    RgbRaster brgb = take(l.trgb, n);
    tiles_ += write_tile_row(writer_, k, ts, l.rows_done / ts, bz, brgb, q_, k == 0 ? error0_ : error_);
    l.rows_done += n;
  }
  // Pairs of rows (and a last odd row at the bottom) go down a level.
  if (below_top && k != span_.last) {
    const bool at_end = l.rows_downsampled + l.dz.height == l.height;
    const int n = at_end ? l.dz.height : l.dz.height - l.dz.height % 2;
    if (n > 0) {
      Raster<float> bz = take(l.dz, n);
      RgbRaster brgb = take(l.drgb, n);
      l.rows_downsampled += n;
      push(k + 1, downsample(bz, mode_), downsample(brgb, bz));
    }
  }
}

}  // namespace voxel::ingest_detail
