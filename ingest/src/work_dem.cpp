#include "work_dem.hpp"

#include <cmath>
#include <limits>
#include <vector>

#include <cpl_conv.h>
#include <gdal_alg.h>

#include "voxel/core/error.hpp"

namespace voxel::ingest_detail {

WorkDem::WorkDem(const DemSource& src, const std::string& work_dir, const std::string& dem_path, int strip_rows)
    : path_(work_dir + "/dem.tif"), dem_path_(dem_path), width_(src.grid.width), height_(src.grid.height) {
  const char* create_options[] = {"TILED=YES", "BLOCKXSIZE=256", "BLOCKYSIZE=256", "BIGTIFF=IF_SAFER", nullptr};
  ds_.reset(GDALCreate(GDALGetDriverByName("GTiff"), path_.c_str(), width_, height_, 1, GDT_Float32,
                       const_cast<char**>(create_options)));
  if (!ds_) throw Error(work_dir, "cannot create the work raster" + last_gdal_error());
  GDALRasterBandH out = GDALGetRasterBand(ds_.get(), 1);
  GDALSetRasterNoDataValue(out, std::numeric_limits<double>::quiet_NaN());
  GDALRasterBandH in = GDALGetRasterBand(src.dataset(), 1);
  GDALRasterBandH mask = GDALGetMaskBand(in);
  std::vector<float> z(std::size_t(width_) * strip_rows);
  std::vector<std::uint8_t> valid(z.size());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  double sum = 0;
  for (int y0 = 0; y0 < height_; y0 += strip_rows) {
    const int n = std::min(strip_rows, height_ - y0);
    CPLErrorReset();
    if (GDALRasterIO(in, GF_Read, 0, y0, width_, n, z.data(), width_, n, GDT_Float32, 0, 0) != CE_None ||
        GDALRasterIO(mask, GF_Read, 0, y0, width_, n, valid.data(), width_, n, GDT_Byte, 0, 0) != CE_None)
      throw Error(dem_path, "cannot be read" + last_gdal_error());
    for (std::size_t k = 0; k < std::size_t(width_) * n; ++k) {
      float& v = z[k];
      if (valid[k] == 0 || !std::isfinite(v)) {
        v = nan;
        ++voids_;
      } else {
        if (src.has_scale_offset) v = float(src.band_offset + src.band_scale * v);
        sum += v;
      }
    }
    if (GDALRasterIO(out, GF_Write, 0, y0, width_, n, z.data(), width_, n, GDT_Float32, 0, 0) != CE_None)
      throw Error(work_dir, "cannot write the work raster (disk full?)" + last_gdal_error());
  }
  // Blocks may still sit in GDAL's cache: flush now so a full disk is reported here, not lost
  // in a destructor.
  CPLErrorReset();
  GDALFlushCache(ds_.get());
  if (CPLGetLastErrorType() == CE_Failure)
    throw Error(work_dir, "cannot write the work raster (disk full?)" + last_gdal_error());
  const std::int64_t total = std::int64_t(width_) * height_;
  if (voids_ == total) throw Error(dem_path, "has no valid elevation samples (all nodata or NaN)");
  valid_mean_ = sum / double(total - voids_);
}

void WorkDem::fill_voids() {
  if (voids_ == 0) return;
  const double search = 1.5 * std::max(width_, height_);
  // Its scratch rasters go to the work folder, not to the current directory.
  const std::string dir = path_.substr(0, path_.rfind('/'));
  CPLSetThreadLocalConfigOption("CPL_TMPDIR", dir.c_str());
  const char* options[] = {"TEMP_FILE_DRIVER=GTiff", nullptr};
  CPLErrorReset();
  const CPLErr err = GDALFillNodata(GDALGetRasterBand(ds_.get(), 1), nullptr, search, 0, 0,
                                    const_cast<char**>(options), nullptr, nullptr);
  CPLSetThreadLocalConfigOption("CPL_TMPDIR", nullptr);
  if (err != CE_None) throw Error(dem_path_, "filling voids failed" + last_gdal_error());
  CPLErrorReset();
  GDALFlushCache(ds_.get());
  if (CPLGetLastErrorType() == CE_Failure) throw Error(dir, "cannot write the work raster (disk full?)" + last_gdal_error());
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
  for (float& v : r.v)
    if (std::isnan(v)) v = float(valid_mean_);
  return r;
}

}  // namespace voxel::ingest_detail
