#include "work_dem.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <fcntl.h>
#include <unistd.h>
#include <atomic>
#include <cerrno>
#include <cstring>

#include <cpl_conv.h>
#include <gdal_priv.h>  // ARE_REAL_EQUAL, the test GDAL's nodata mask makes

#include <memory>
#include <optional>

#include "ingest_trace.hpp"
#include "side_thread.hpp"
#include "void_components.hpp"
#include "void_fill.hpp"
#include "voxel/core/error.hpp"
#include "voxel/core/thread_pool.hpp"

namespace voxel::ingest_detail {

namespace {

// How voids are told from the values. GDAL's mask band is read beside them, except where that mask
// is a test of the values themselves (a nodata value: GDALNoDataMaskBand, which would read the band
// a second time) and the Float32 values just read allow the same test exactly: a Float32 band (the
// same ARE_REAL_EQUAL GDAL makes) or an 8/16-bit integer band with an integral nodata in its range
// (every such value is exact in a float). Everything else (masks, alpha, Float64, 32-bit integers)
// reads the mask band.
struct VoidTest {
  enum Kind { mask_band, all_valid, nodata_near, nodata_exact } kind = mask_band;
  float nodata = 0;
  bool is_void(float v) const {
    return kind == nodata_near ? ARE_REAL_EQUAL(v, nodata) : kind == nodata_exact && v == nodata;
  }
};

VoidTest void_test(GDALRasterBandH band) {
  const int flags = GDALGetMaskFlags(band);
  if (flags == GMF_ALL_VALID) return {VoidTest::all_valid};
  if (flags != GMF_NODATA) return {};
  int has = 0;
  const double nodata = GDALGetRasterNoDataValue(band, &has);
  if (!has) return {};
  const GDALDataType type = GDALGetRasterDataType(band);
  if (type == GDT_Float32) return {VoidTest::nodata_near, float(nodata)};
  const bool integral = std::isfinite(nodata) && nodata == std::floor(nodata);
  if (type == GDT_Byte && integral && nodata >= 0 && nodata <= 255) return {VoidTest::nodata_exact, float(nodata)};
  if (type == GDT_UInt16 && integral && nodata >= 0 && nodata <= 65535) return {VoidTest::nodata_exact, float(nodata)};
  if (type == GDT_Int16 && integral && nodata >= -32768 && nodata <= 32767)
    return {VoidTest::nodata_exact, float(nodata)};
  return {};
}

}  // namespace

void WorkDem::read_source(const DemSource& src, GDALDatasetH ds, int y0, int y1, Raster<float>& win) {
  GDALRasterBandH in = GDALGetRasterBand(ds, 1);
  const VoidTest test = void_test(in);
  const int rows = y1 - y0;
  const std::size_t first = win.v.size(), count = std::size_t(width_) * rows;
  win.v.resize(first + count);  // read straight into the window's tail
  win.height += rows;
  float* z = win.v.data() + first;
  std::vector<std::uint8_t> valid(test.kind == VoidTest::mask_band ? count : 0);
  CPLErrorReset();
  {
    TraceSpan span("gdal read");
    if (GDALRasterIO(in, GF_Read, 0, y0, width_, rows, z, width_, rows, GDT_Float32, 0, 0) != CE_None)
      throw Error(dem_path_, "cannot be read" + last_gdal_error());
  }
  if (test.kind == VoidTest::mask_band) {
    TraceSpan span("gdal mask");
    if (GDALRasterIO(GDALGetMaskBand(in), GF_Read, 0, y0, width_, rows, valid.data(), width_, rows, GDT_Byte, 0, 0) !=
        CE_None)
      throw Error(dem_path_, "cannot be read" + last_gdal_error());
  }
  TraceSpan span("void scan");
  const float nan = std::numeric_limits<float>::quiet_NaN();
  // Counted here, then added to voids_ atomically: two readers' rows (a part's window need not
  // start on a strip boundary) can fall in the same strip's counter.
  const std::size_t first_strip = std::size_t(y0) / std::size_t(strip_);
  std::vector<std::int64_t> counted(std::size_t(y1 - 1) / std::size_t(strip_) - first_strip + 1, 0);
  for (std::size_t k = 0; k < count; ++k) {
    float& v = z[k];
    if (!std::isfinite(v) || (valid.empty() ? test.is_void(v) : valid[k] == 0)) {
      v = nan;
      ++counted[std::size_t(y0 + int(k / std::size_t(width_))) / std::size_t(strip_) - first_strip];
    } else if (src.has_scale_offset) {
      v = float(src.band_offset + src.band_scale * v);
    }
  }
  for (std::size_t i = 0; i < counted.size(); ++i)
    if (counted[i]) std::atomic_ref<std::int64_t>(voids_[first_strip + i]).fetch_add(counted[i]);
}

WorkDem::WorkDem(const DemSource& src, const std::string& work_dir, const std::string& dem_path, const WorkSpec& spec)
    : path_(work_dir + "/dem.f32"),
      dir_(work_dir),
      dem_path_(dem_path),
      width_(src.grid.width),
      height_(src.grid.height),
      strip_(spec.strip_rows) {
  const std::size_t strips = std::size_t((height_ + strip_ - 1) / strip_);
  voids_.assign(strips, 0);
  filled_.assign(strips, 0);
  if (spec.store) {
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
    if (fd_ < 0) throw Error(work_dir, "cannot create the work raster (" + std::string(std::strerror(errno)) + ")");
  }
  const bool fill = spec.fill_distance > 0;
  const int halo = fill_halo(spec.fill_distance);
  const int y_begin = spec.y_begin, y_end = spec.y_end < 0 ? height_ : spec.y_end;
  // The rows to copy: every row, or a part's rows and the fill's halo.
  int ca = 0, cb = height_;
  if (spec.plan) {
    ca = std::max(0, y_begin - halo);
    cb = std::min(height_, y_end + halo);
    min_ = spec.plan->min_m;
    max_ = spec.plan->max_m;
  }
  // Pass 1: the copy, the voids' rows streamed into the enclosure test.
  std::unique_ptr<VoidComponents> components;
  if (!spec.plan && fill && !spec.periodic)
    components = std::make_unique<VoidComponents>(width_, height_, spec.runs_dir);
  // Strips are read in batches, one per reader (each its own GDAL handle), in parallel: the caller
  // with the DEM's handle, a side thread with a second one that it opened itself (side_thread.hpp:
  // a handle stays on its thread); each reader scans and writes its own strip (distinct counters
  // and file ranges); the enclosure test then takes the batch's rows in order. At most one strip a
  // reader is alive.
  std::optional<SideThread> side;
  std::vector<GDALDatasetH> handles{src.dataset()};
  if (second_reader_possible(src)) {
    side.emplace();
    side->run([&] { open_second_reader(src); });
    side->wait();
    if (!readers_.empty()) handles.push_back(readers_.back().get());
  }
  const int batch = int(handles.size());
  struct Strip {
    Raster<float> z;
    double min_m = 1e300, max_m = -1e300;
  };
  std::vector<Strip> read(std::size_t(batch), Strip{});
  for (int b0 = ca; b0 < cb; b0 += batch * strip_) {
    const int n = std::min(batch, (cb - b0 + strip_ - 1) / strip_);
    auto read_strip = [&](int t) {
      const int y0 = b0 + t * strip_, y1 = std::min(cb, y0 + strip_);
      Strip& s = read[std::size_t(t)];
      s.z = Raster<float>(width_, 0);
      read_source(src, handles[std::size_t(t)], y0, y1, s.z);
      std::optional<TraceSpan> span(std::in_place, "range scan");
      if (!spec.plan)
        for (const float v : s.z.v) {
          if (std::isnan(v)) continue;
          s.min_m = std::min(s.min_m, double(v));
          s.max_m = std::max(s.max_m, double(v));
        }
      span.emplace("work write");
      if (spec.store) write_all(s.z.v.data(), s.z.v.size() * sizeof(float), off_t(y0) * width_ * off_t(sizeof(float)));
    };
    if (n > 1) side->run([&] { read_strip(1); });
    try {
      read_strip(0);
    } catch (...) {
      if (n > 1) side->run([] {});  // waits until the side's strip is done: it reads this frame
      throw;
    }
    if (n > 1) side->wait();
    for (int t = 0; t < n; ++t) {
      Strip& s = read[std::size_t(t)];
      min_ = std::min(min_, s.min_m);
      max_ = std::max(max_, s.max_m);
      s.min_m = 1e300;
      s.max_m = -1e300;
      if (components) {
        TraceSpan span("void runs");
        for (int r = 0; r < s.z.height; ++r) components->add_row(b0 + t * strip_ + r, &s.z.at(0, r));
      }
    }
  }
  read.clear();
  if (side) side->run([&] { readers_.clear(); });  // closed on the thread that opened it
  side.reset();
  // The source's blocks are not needed again: drop them from GDAL's cache (peak memory).
  GDALFlushCache(src.dataset());
  if (src.warped) GDALFlushCache(src.source.get());
  const std::int64_t total = std::int64_t(width_) * height_;
  if (!spec.plan && voids() == total) throw Error(dem_path, "has no valid elevation samples (all nodata or NaN)");
  std::int64_t read_voids = 0;
  for (auto v : voids_) read_voids += v;
  if (!fill || read_voids == 0) return;
  std::string runs_dir = spec.plan ? spec.plan->runs_dir : spec.runs_dir;
  if (!spec.plan) {
    enclosed_ = spec.periodic ? read_voids : components->finish();
    if (enclosed_ == 0) runs_dir.clear();
  }
  if (!spec.store || (!spec.periodic && runs_dir.empty())) return;
  fill_voids(spec, halo, runs_dir, y_begin, y_end);
}

// Pass 2: the fill, over a rolling window of unfilled rows [wa, wb) read back from the copy: the
// strip plus `halo` rows either side. Rows are read before their strip is written, so only
// original valid samples are fixed values of the solve. The window of strip [y0, y1) is
// [y0 - halo, y1 + halo) clamped to the grid, whichever strip the pass starts from.
void WorkDem::fill_voids(const WorkSpec& spec, int halo, const std::string& runs_dir, int y_begin, int y_end) {
  TraceSpan span("fill");
  const EnclosedRuns runs(runs_dir, width_, height_);
  Raster<float> win(width_, 0);
  int wa = std::max(0, y_begin - halo), wb = wa;
  for (int y0 = y_begin; y0 < y_end; y0 += strip_) {
    const int y1 = std::min(y_end, y0 + strip_);
    const int need = std::min(height_, y1 + halo);
    if (need > wb) {
      Raster<float> more = rows(wb, need, false);
      win.v.insert(win.v.end(), more.v.begin(), more.v.end());
      win.height += more.height;
      wb = need;
    }
    EnclosedVoids mask;
    if (spec.periodic) {  // every void is enclosed: the window's own voids
      mask = EnclosedVoids(width_, wa, wb);
      for (int r = 0; r < win.height; ++r)
        for (int c = 0; c < width_; ++c)
          if (std::isnan(win.at(c, r))) mask.mark_void(c, wa + r);
    } else {
      mask = runs.window(wa, wb);
    }
    std::int64_t count = 0;
    Raster<float> z = fill_rows(win, wa, y0, y1, spec.fill_distance, mask, count);
    if (count > 0) {
      filled_[std::size_t(y0 / strip_)] += count;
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

std::int64_t WorkDem::voids_in(int y0, int y1) const {
  std::int64_t n = 0;
  for (int s = y0 / strip_; s < (y1 + strip_ - 1) / strip_; ++s) n += voids_[std::size_t(s)];
  return n;
}

std::int64_t WorkDem::filled_in(int y0, int y1) const {
  std::int64_t n = 0;
  for (int s = y0 / strip_; s < (y1 + strip_ - 1) / strip_; ++s) n += filled_[std::size_t(s)];
  return n;
}

// A second handle of the same dataset (GDAL handles are not shared by threads), while there are
// strips for two readers and CPUs for two: a file is opened again from its path; a warped grid
// (GDAL's in-memory warped VRT) from its own VRT description (metadata domain xml:VRT), which
// names the file and the warp options, so that both compute the same samples. A remote input
// keeps one reader (its reads are the network's, and a second handle would fetch its header and
// blocks again), as do the band-1 view and a dataset that cannot be opened again.
bool WorkDem::second_reader_possible(const DemSource& src) const {
  const int wanted = std::min(2, std::min(pool_threads(), (height_ + strip_ - 1) / strip_));
  return !src.band1 && wanted >= 2 && !is_remote_path(dem_path_);
}

void WorkDem::open_second_reader(const DemSource& src) {
  try {
    if (src.warped) {
      char** xml = GDALGetMetadata(src.warped.get(), "xml:VRT");
      if (!xml || !xml[0]) return;
      DatasetPtr again(GDALOpenEx(xml[0], GDAL_OF_RASTER | GDAL_OF_READONLY, nullptr, nullptr, nullptr));
      if (!again || GDALGetRasterXSize(again.get()) != width_ || GDALGetRasterYSize(again.get()) != height_) return;
      readers_.push_back(std::move(again));
    } else {
      readers_.push_back(open_raster(dem_path_));
    }
  } catch (const Error&) {
    readers_.clear();  // one reader, as before
  }
}

WorkDem::~WorkDem() {
  if (fd_ < 0) return;
  ::close(fd_);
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
  TraceSpan span("work read");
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
