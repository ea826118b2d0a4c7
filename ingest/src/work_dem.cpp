#include "work_dem.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <cpl_conv.h>

#include "void_fill.hpp"
#include "voxel/core/error.hpp"

namespace voxel::ingest_detail {

Raster<float> WorkDem::read_source(const DemSource& src, int y0, int y1) {
  GDALRasterBandH in = GDALGetRasterBand(src.dataset(), 1);
  GDALRasterBandH mask = GDALGetMaskBand(in);
  Raster<float> z(width_, y1 - y0);
  std::vector<std::uint8_t> valid(z.v.size());
  CPLErrorReset();
  if (GDALRasterIO(in, GF_Read, 0, y0, width_, z.height, z.v.data(), width_, z.height, GDT_Float32, 0, 0) != CE_None ||
      GDALRasterIO(mask, GF_Read, 0, y0, width_, z.height, valid.data(), width_, z.height, GDT_Byte, 0, 0) != CE_None)
    throw Error(dem_path_, "cannot be read" + last_gdal_error());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t k = 0; k < z.v.size(); ++k) {
    float& v = z.v[k];
    if (valid[k] == 0 || !std::isfinite(v)) {
      v = nan;
      ++voids_;
    } else if (src.has_scale_offset) {
      v = float(src.band_offset + src.band_scale * v);
    }
  }
  return z;
}

WorkDem::WorkDem(const DemSource& src, const std::string& work_dir, const std::string& dem_path, int strip_rows,
                 int fill_distance)
    : path_(work_dir + "/dem.tif"), dem_path_(dem_path), width_(src.grid.width), height_(src.grid.height) {
  const char* create_options[] = {"TILED=YES", "BLOCKXSIZE=256", "BLOCKYSIZE=256", "BIGTIFF=IF_SAFER", nullptr};
  ds_.reset(GDALCreate(GDALGetDriverByName("GTiff"), path_.c_str(), width_, height_, 1, GDT_Float32,
                       const_cast<char**>(create_options)));
  if (!ds_) throw Error(work_dir, "cannot create the work raster" + last_gdal_error());
  GDALRasterBandH out = GDALGetRasterBand(ds_.get(), 1);
  GDALSetRasterNoDataValue(out, std::numeric_limits<double>::quiet_NaN());
  // A rolling window of source rows [wa, wb): the strip plus fill_distance rows either side,
  // so one read of the source serves both the copy and the fill.
  const int halo = std::max(0, fill_distance);
  Raster<float> win(width_, 0);
  int wa = 0, wb = 0;
  for (int y0 = 0; y0 < height_; y0 += strip_rows) {
    const int y1 = std::min(height_, y0 + strip_rows);
    const int need = std::min(height_, y1 + halo);
    if (need > wb) {
      Raster<float> more = read_source(src, wb, need);
      win.v.insert(win.v.end(), more.v.begin(), more.v.end());
      win.height += more.height;
      wb = need;
    }
    Raster<float> z = fill_rows(win, wa, y0, y1, fill_distance, filled_);
    for (float v : z.v)
      if (!std::isnan(v)) {
        min_ = std::min(min_, double(v));
        max_ = std::max(max_, double(v));
      }
    if (GDALRasterIO(out, GF_Write, 0, y0, width_, z.height, z.v.data(), width_, z.height, GDT_Float32, 0, 0) != CE_None)
      throw Error(work_dir, "cannot write the work raster (disk full?)" + last_gdal_error());
    // Keep only the rows the next strip's fill can reach.
    const int keep_from = std::max(wa, y1 - halo);
    win.v.erase(win.v.begin(), win.v.begin() + std::ptrdiff_t(std::size_t(keep_from - wa) * width_));
    win.height -= keep_from - wa;
    wa = keep_from;
  }
  // Blocks may still sit in GDAL's cache: flush now so a full disk is reported here, not lost
  // in a destructor.
  CPLErrorReset();
  GDALFlushCache(ds_.get());
  if (CPLGetLastErrorType() == CE_Failure)
    throw Error(work_dir, "cannot write the work raster (disk full?)" + last_gdal_error());
  const std::int64_t total = std::int64_t(width_) * height_;
  if (voids_ == total) throw Error(dem_path, "has no valid elevation samples (all nodata or NaN)");
}

Raster<float> WorkDem::rows(int y0, int y1, bool wrap) const {
  Raster<float> r(width_, y1 - y0);
  GDALRasterBandH b = GDALGetRasterBand(ds_.get(), 1);
  int y = y0;
  while (y < y1) {
    // A run of rows that is contiguous in the file.
    const int src = wrap ? ((y % height_) + height_) % height_ : y;
    const int n = std::min(y1 - y, height_ - src);
    if (src < 0 || n <= 0) throw Error(dem_path_, "internal: row window outside the grid");
    if (GDALRasterIO(b, GF_Read, 0, src, width_, n, &r.at(0, y - y0), width_, n, GDT_Float32, 0, 0) != CE_None)
      throw Error(dem_path_, "cannot read the work raster" + last_gdal_error());
    y += n;
  }
  return r;
}

}  // namespace voxel::ingest_detail
