#include "work_dem.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <fcntl.h>
#include <unistd.h>
#include <cerrno>
#include <cstring>

#include <cpl_conv.h>

#include "void_fill.hpp"
#include "voxel/core/error.hpp"

namespace voxel::ingest_detail {

void WorkDem::read_source(const DemSource& src, int y0, int y1, Raster<float>& win) {
  GDALRasterBandH in = GDALGetRasterBand(src.dataset(), 1);
  GDALRasterBandH mask = GDALGetMaskBand(in);
  const int rows = y1 - y0;
  const std::size_t first = win.v.size(), count = std::size_t(width_) * rows;
  win.v.resize(first + count);  // read straight into the window's tail
  win.height += rows;
  float* z = win.v.data() + first;
  std::vector<std::uint8_t> valid(count);
  CPLErrorReset();
  if (GDALRasterIO(in, GF_Read, 0, y0, width_, rows, z, width_, rows, GDT_Float32, 0, 0) != CE_None ||
      GDALRasterIO(mask, GF_Read, 0, y0, width_, rows, valid.data(), width_, rows, GDT_Byte, 0, 0) != CE_None)
    throw Error(dem_path_, "cannot be read" + last_gdal_error());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t k = 0; k < count; ++k) {
    float& v = z[k];
    if (valid[k] == 0 || !std::isfinite(v)) {
      v = nan;
      ++voids_;
    } else if (src.has_scale_offset) {
      v = float(src.band_offset + src.band_scale * v);
    }
  }
}

WorkDem::WorkDem(const DemSource& src, const std::string& work_dir, const std::string& dem_path, int strip_rows,
                 int fill_distance, bool periodic)
    : path_(work_dir + "/dem.f32"),
      dir_(work_dir),
      dem_path_(dem_path),
      width_(src.grid.width),
      height_(src.grid.height) {
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd_ < 0) throw Error(work_dir, "cannot create the work raster (" + std::string(std::strerror(errno)) + ")");
  // Pass 1: the copy, with the voids marked for the enclosure test.
  const bool fill = fill_distance > 0;
  EnclosedVoids voids(fill ? width_ : 0, fill ? height_ : 0);
  for (int y0 = 0; y0 < height_; y0 += strip_rows) {
    const int y1 = std::min(height_, y0 + strip_rows);
    Raster<float> z(width_, 0);
    read_source(src, y0, y1, z);
    for (int r = 0; r < z.height; ++r)
      for (int c = 0; c < width_; ++c) {
        const float v = z.at(c, r);
        if (std::isnan(v)) {
          if (fill) voids.mark_void(c, y0 + r);
          continue;
        }
        min_ = std::min(min_, double(v));
        max_ = std::max(max_, double(v));
      }
    write_all(z.v.data(), z.v.size() * sizeof(float), off_t(y0) * width_ * off_t(sizeof(float)));
  }
  // The source's blocks are not needed again: drop them from GDAL's cache (peak memory).
  GDALFlushCache(src.dataset());
  if (src.warped) GDALFlushCache(src.source.get());
  const std::int64_t total = std::int64_t(width_) * height_;
  if (voids_ == total) throw Error(dem_path, "has no valid elevation samples (all nodata or NaN)");
  if (!fill || voids_ == 0) return;
  if (!periodic) voids.clear_outside();
  enclosed_ = voids.count();
  if (enclosed_ == 0) return;

  // Pass 2: the fill, over a rolling window of unfilled rows [wa, wb) read back from the copy:
  // the strip plus fill_halo rows either side. Rows are read before their strip is written, so
  // only original valid samples are fixed values of the solve.
  const int halo = fill_halo(fill_distance);
  Raster<float> win(width_, 0);
  int wa = 0, wb = 0;
  for (int y0 = 0; y0 < height_; y0 += strip_rows) {
    const int y1 = std::min(height_, y0 + strip_rows);
    const int need = std::min(height_, y1 + halo);
    if (need > wb) {
      Raster<float> more = rows(wb, need, false);
      win.v.insert(win.v.end(), more.v.begin(), more.v.end());
      win.height += more.height;
      wb = need;
    }
    const std::int64_t before = filled_;
    Raster<float> z = fill_rows(win, wa, y0, y1, fill_distance, voids, filled_);
    if (filled_ > before) {
      // A harmonic fill stays within its rim's heights; the clamp only removes the solver's residue.
      for (float& v : z.v)
        if (!std::isnan(v)) v = float(std::clamp(double(v), min_, max_));
      write_all(z.v.data(), z.v.size() * sizeof(float), off_t(y0) * width_ * off_t(sizeof(float)));
    }
    const int keep_from = std::max(wa, y1 - halo);
    win.v.erase(win.v.begin(), win.v.begin() + std::ptrdiff_t(std::size_t(keep_from - wa) * width_));
    win.height -= keep_from - wa;
    wa = keep_from;
  }
}

WorkDem::~WorkDem() {
  if (fd_ >= 0) ::close(fd_);
  ::unlink(path_.c_str());
}

void WorkDem::write_all(const void* data, std::size_t bytes, off_t at) {
  const char* p = static_cast<const char*>(data);
  while (bytes > 0) {
    const ssize_t n = ::pwrite(fd_, p, bytes, at);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0)
      throw Error(dir_, "cannot write the work raster (disk full?) (" +
                            std::string(n < 0 ? std::strerror(errno) : "short write") + ")");
    p += n;
    bytes -= std::size_t(n);
    at += n;
  }
}

Raster<float> WorkDem::rows(int y0, int y1, bool wrap) const {
  Raster<float> r(width_, y1 - y0);
  int y = y0;
  while (y < y1) {
    // A run of rows that is contiguous in the file.
    const int src = wrap ? ((y % height_) + height_) % height_ : y;
    const int n = std::min(y1 - y, height_ - src);
    if (src < 0 || n <= 0) throw Error(dem_path_, "internal: row window outside the grid");
    char* p = reinterpret_cast<char*>(&r.at(0, y - y0));
    std::size_t bytes = std::size_t(width_) * n * sizeof(float);
    off_t at = off_t(src) * width_ * off_t(sizeof(float));
    while (bytes > 0) {
      const ssize_t got = ::pread(fd_, p, bytes, at);
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0)
        throw Error(dir_,
                    "cannot read the work raster (" + std::string(got < 0 ? std::strerror(errno) : "short read") + ")");
      p += got;
      bytes -= std::size_t(got);
      at += got;
    }
    y += n;
  }
  return r;
}

}  // namespace voxel::ingest_detail
