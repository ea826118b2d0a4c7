#pragma once
// Helpers for the ingest tests: small GeoTIFFs built with GDAL, a scratch folder per test, and
// reading back what a dataset stores.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <numbers>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include <gdal.h>
#include <gtest/gtest.h>
#include <ogr_srs_api.h>

#include "voxel/ingest/ingest.hpp"
#include "voxel/render/dataset.hpp"
#include "voxel/render/png.hpp"

namespace ingest_test {

namespace fs = std::filesystem;

inline std::string shared_geotiff(const std::string& name) {
  return std::string(VOXEL_SHARED_DATA) + "/geotiff/" + name;
}

#define SKIP_WITHOUT_SHARED(path)                                                              \
  do {                                                                                         \
    if (!std::filesystem::exists(path)) GTEST_SKIP() << "shared test data absent: " << (path); \
  } while (0)

// A fresh folder under the system temp dir, removed at the end of the test.
class Scratch : public ::testing::Test {
 protected:
  void SetUp() override {
    GDALAllRegister();
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("voxel_ingest_" + std::string(info->test_suite_name()) + "_" + info->name() +
                                        "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(dir_, ec);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

// Writes a one-band Float32 GeoTIFF whose sample (i, j) is f(i, j); srs empty: no georeferencing.
// With `bands` > 1, band b holds f(i, j) + 1000 (b - 1): extra bands that ingest must not read.
inline void write_dem(const std::string& path, int w, int h, const std::array<double, 6>& gt, const std::string& srs,
                      const std::function<double(int, int)>& f, std::optional<double> nodata = std::nullopt,
                      GDALDataType type = GDT_Float32, int bands = 1) {
  GDALDriverH drv = GDALGetDriverByName("GTiff");
  GDALDatasetH ds = GDALCreate(drv, path.c_str(), w, h, bands, type, nullptr);
  ASSERT_NE(ds, nullptr) << path;
  if (!srs.empty()) {
    GDALSetGeoTransform(ds, const_cast<double*>(gt.data()));
    OGRSpatialReferenceH s = OSRNewSpatialReference(nullptr);
    ASSERT_EQ(OSRSetFromUserInput(s, srs.c_str()), OGRERR_NONE) << srs;
    GDALSetSpatialRef(ds, s);
    OSRDestroySpatialReference(s);
  }
  std::vector<double> row(w);
  for (int band = 1; band <= bands; ++band) {
    GDALRasterBandH b = GDALGetRasterBand(ds, band);
    if (nodata) GDALSetRasterNoDataValue(b, *nodata);
    for (int j = 0; j < h; ++j) {
      for (int i = 0; i < w; ++i) row[i] = f(i, j) + 1000.0 * (band - 1);
      ASSERT_EQ(GDALRasterIO(b, GF_Write, 0, j, w, 1, row.data(), w, 1, GDT_Float64, 0, 0), CE_None);
    }
  }
  GDALClose(ds);
}

// Writes an RGB Byte GeoTIFF whose pixel (i, j) is f(i, j) (packed 0xRRGGBB).
inline void write_rgb(const std::string& path, int w, int h, const std::array<double, 6>& gt, const std::string& srs,
                      const std::function<unsigned(int, int)>& f) {
  GDALDatasetH ds = GDALCreate(GDALGetDriverByName("GTiff"), path.c_str(), w, h, 3, GDT_Byte, nullptr);
  ASSERT_NE(ds, nullptr) << path;
  GDALSetGeoTransform(ds, const_cast<double*>(gt.data()));
  OGRSpatialReferenceH s = OSRNewSpatialReference(nullptr);
  OSRSetFromUserInput(s, srs.c_str());
  GDALSetSpatialRef(ds, s);
  OSRDestroySpatialReference(s);
  std::vector<unsigned char> row(w);
  for (int b = 0; b < 3; ++b) {
    for (int j = 0; j < h; ++j) {
      for (int i = 0; i < w; ++i) row[i] = (f(i, j) >> (16 - 8 * b)) & 0xff;
      ASSERT_EQ(GDALRasterIO(GDALGetRasterBand(ds, b + 1), GF_Write, 0, j, w, 1, row.data(), w, 1, GDT_Byte, 0, 0),
                CE_None);
    }
  }
  GDALClose(ds);
}

// Band 1 of a raster read whole with GDAL, as double.
struct GdalGrid {
  int w = 0, h = 0;
  std::vector<double> v;
  double at(int i, int j) const { return v[std::size_t(j) * w + i]; }
};
inline GdalGrid read_band(const std::string& path, int band = 1) {
  GdalGrid g;
  GDALDatasetH ds = GDALOpen(path.c_str(), GA_ReadOnly);
  if (!ds) return g;
  g.w = GDALGetRasterXSize(ds);
  g.h = GDALGetRasterYSize(ds);
  g.v.resize(std::size_t(g.w) * g.h);
  if (GDALRasterIO(GDALGetRasterBand(ds, band), GF_Read, 0, 0, g.w, g.h, g.v.data(), g.w, g.h, GDT_Float64, 0, 0) !=
      CE_None)
    g.v.clear();
  GDALClose(ds);
  return g;
}

// The level-k colour (channel 0) and height code of sample (i, j), through the renderer's PNG reader.
struct DatasetReader {
  std::string dir;
  voxel::Manifest m;
  explicit DatasetReader(std::string d) : dir(std::move(d)), m(voxel::read_manifest(dir)) {}
  int code(int level, int i, int j) const {
    const auto key = std::make_tuple(level, i / m.tile_size, j / m.tile_size);
    auto it = tiles_.find(key);
    if (it == tiles_.end())
      it =
          tiles_
              .emplace(key, voxel::read_png_grey(voxel::tile_path(dir, level, i / m.tile_size, j / m.tile_size, false)))
              .first;
    return it->second.at(i % m.tile_size, j % m.tile_size);
  }
  mutable std::map<std::tuple<int, int, int>, voxel::GreyImage> tiles_;  // decoded height tiles
  double metres(int level, int i, int j) const { return m.offset + m.scale * code(level, i, j); }
  // A whole level-0 map assembled from its tiles: value(tile, c, r) of every sample of each tile
  // that read_tile(tx, ty) decodes.
  template <class ReadTile, class Value>
  GdalGrid level0(ReadTile read_tile, Value value) const {
    GdalGrid g;
    g.w = m.width;
    g.h = m.height;
    g.v.resize(std::size_t(g.w) * g.h);
    for (int ty = 0; ty * m.tile_size < m.height; ++ty)
      for (int tx = 0; tx * m.tile_size < m.width; ++tx) {
        const auto img = read_tile(tx, ty);
        for (int r = 0; r < img.height; ++r)
          for (int c = 0; c < img.width; ++c)
            g.v[std::size_t(ty * m.tile_size + r) * g.w + tx * m.tile_size + c] = value(img, c, r);
      }
    return g;
  }
  GdalGrid color0(int ch = 0) const {  // channel ch of the colour
    return level0([&](int tx, int ty) { return voxel::read_png_rgb(voxel::tile_path(dir, 0, tx, ty, true)); },
                  [ch](const voxel::Image& img, int c, int r) { return img.pixel(c, r)[ch]; });
  }
  GdalGrid heights0() const {  // metres
    return level0([&](int tx, int ty) { return voxel::read_png_grey(voxel::tile_path(dir, 0, tx, ty, false)); },
                  [&](const voxel::GreyImage& img, int c, int r) { return m.offset + m.scale * img.at(c, r); });
  }
};

// Analytic gdaldem-scale shade of a plane with gradient (dz/dx east, dz/dy north) in m/m.
inline double plane_shade(double dzdx_east, double dzdy_north, double azimuth, double altitude, double z = 1) {
  const double d = std::numbers::pi / 180;
  const double nx = -dzdx_east * z, ny = -dzdy_north * z, nz = 1;
  const double n = std::sqrt(nx * nx + ny * ny + nz * nz);
  const double sx = std::sin(azimuth * d) * std::cos(altitude * d), sy = std::cos(azimuth * d) * std::cos(altitude * d),
               sz = std::sin(altitude * d);
  const double cang = (nx * sx + ny * sy + nz * sz) / n;
  return cang <= 0 ? 1.0 : 1.0 + 254.0 * cang;
}

inline int run_command(const std::string& cmd) {
  const int rc = std::system((cmd + " > /dev/null 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

}  // namespace ingest_test
