#include "pyramid_writer.hpp"

#include <algorithm>
#include <cstring>
#include <optional>

#include "dataset_output.hpp"
#include "ingest_trace.hpp"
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

void PyramidWriter::push_level0(Raster<float> z, RgbRaster rgb) {
  TraceSpan span("pyramid", levels_[0].rows_done / m_.tile_size);
  push(0, std::move(z), std::move(rgb));
}

void PyramidWriter::push(int k, Raster<float> z, RgbRaster rgb) {
  Level& l = levels_[k];
  const bool below_top = k + 1 < int(levels_.size());
  if (k >= span_.first_written) write_tiles(l, k, z, rgb);
  if (!below_top) return;
  // The next level is another writer's: the rows wait in the tail, the first ones moved there
  // (a part of one strip keeps the strip itself, not a copy of it).
  if (k == span_.last) {
    if (tail_z_.height == 0) {
      tail_z_ = std::move(z);
      tail_rgb_ = std::move(rgb);
      return;
    }
    append(tail_z_, z);
    append(tail_rgb_, rgb);
    return;
  }
  // Pairs of rows (and a last odd row at the bottom) go down a level. Rows that pair up on their
  // own (a strip of an even number of rows, nothing waiting) go down without a copy, and are
  // released before the next level is built: level 0's rows are the largest thing held.
  if (l.dz.height == 0 && z.height > 0 && (z.height % 2 == 0 || l.rows_downsampled + z.height == l.height)) {
    l.rows_downsampled += z.height;
    std::optional<TraceSpan> span(std::in_place, "downsample", k + 1);
    Raster<float> dz = downsample(z, mode_);
    RgbRaster drgb = downsample(rgb, z);
    span.reset();
    z = Raster<float>();
    rgb = RgbRaster();
    push(k + 1, std::move(dz), std::move(drgb));
    return;
  }
  append(l.dz, z);
  append(l.drgb, rgb);
  z = Raster<float>();
  rgb = RgbRaster();
  const bool at_end = l.rows_downsampled + l.dz.height == l.height;
  const int n = at_end ? l.dz.height : l.dz.height - l.dz.height % 2;
  if (n > 0) {
    Raster<float> bz = take(l.dz, n);
    RgbRaster brgb = take(l.drgb, n);
    l.rows_downsampled += n;
    std::optional<TraceSpan> span(std::in_place, "downsample", k + 1);
    Raster<float> dz = downsample(bz, mode_);
    RgbRaster drgb = downsample(brgb, bz);
    span.reset();
    bz = Raster<float>();
    brgb = RgbRaster();
    push(k + 1, std::move(dz), std::move(drgb));
  }
}

void PyramidWriter::write_tiles(Level& l, int k, const Raster<float>& z, const RgbRaster& rgb) {
  const int ts = m_.tile_size;
  double& error = k == 0 ? error0_ : error_;
  // A strip that is exactly the next tile row (or the level's last, shorter one) is written from
  // itself: no copy of level 0's rows (issue 27: the copies were a third of a wide part's peak).
  if (l.tz.height == 0 && (z.height == ts || (z.height < ts && l.rows_done + z.height == l.height))) {
    tiles_ += write_tile_row(writer_, k, ts, l.rows_done / ts, z, rgb, q_, error);
    l.rows_done += z.height;
    return;
  }
  append(l.tz, z);
  append(l.trgb, rgb);
  // Complete tile rows (or the last, shorter one) go to disk.
  while (l.tz.height >= ts || (l.tz.height > 0 && l.rows_done + l.tz.height == l.height)) {
    const int n = std::min(ts, l.tz.height);
    Raster<float> bz = take(l.tz, n);
    RgbRaster brgb = take(l.trgb, n);
    tiles_ += write_tile_row(writer_, k, ts, l.rows_done / ts, bz, brgb, q_, error);
    l.rows_done += n;
  }
}

}  // namespace voxel::ingest_detail
