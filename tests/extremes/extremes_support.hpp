#pragma once
// Helpers for the cross-component extremes: a GeoTIFF DEM written with GDAL from a function, an
// ingest into a scratch folder, and the checks every extreme shares (no NaN depth, bounded time).
#include <gdal.h>
#include <gtest/gtest.h>
#include <ogr_srs_api.h>

#include <array>
#include <chrono>
#include <cmath>
#include <functional>
#include <numbers>
#include <string>

#include "temp_dir.hpp"
#include "voxel/ingest/ingest.hpp"
#include "voxel/render/dataset.hpp"
#include "voxel/render/render.hpp"

namespace voxel::test {

// One-band Float64 GeoTIFF; sample (i, j) = f(i, j); gt is GDAL's geotransform; srs for OGR.
inline void write_geotiff(const std::string& path, int w, int h, const std::array<double, 6>& gt,
                          const std::string& srs, const std::function<double(int, int)>& f) {
  GDALAllRegister();
  GDALDatasetH ds = GDALCreate(GDALGetDriverByName("GTiff"), path.c_str(), w, h, 1, GDT_Float64, nullptr);
  ASSERT_NE(ds, nullptr) << path;
  GDALSetGeoTransform(ds, const_cast<double*>(gt.data()));
  OGRSpatialReferenceH s = OSRNewSpatialReference(nullptr);
  ASSERT_EQ(OSRSetFromUserInput(s, srs.c_str()), OGRERR_NONE) << srs;
  OSRSetAxisMappingStrategy(s, OAMS_TRADITIONAL_GIS_ORDER);
  GDALSetSpatialRef(ds, s);
  OSRDestroySpatialReference(s);
  std::vector<double> row(w);
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) row[i] = f(i, j);
    ASSERT_EQ(GDALRasterIO(GDALGetRasterBand(ds, 1), GF_Write, 0, j, w, 1, row.data(), w, 1, GDT_Float64, 0, 0),
              CE_None);
  }
  GDALClose(ds);
}

inline RenderOptions depth_too() {
  RenderOptions o;
  o.want_depth = true;
  return o;
}

// Every depth is +inf (sky) or finite and within [0, distance]: nothing NaN reaches a pixel.
inline void expect_sane_depths(const RenderOutput& out, double distance, const std::string& what) {
  ASSERT_EQ(out.depth.depth.size(), std::size_t(out.image.width) * out.image.height) << what;
  for (float d : out.depth.depth)
    ASSERT_TRUE((std::isinf(d) && d > 0) || (std::isfinite(d) && d >= 0 && d <= distance * 1.0001))
        << what << ": " << d;
}

inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The gdaldem-scale shade (1 + 254 cos of the angle to the sun) of a plane with gradient
// dz/dx east and dz/dy north (m/m), sun at azimuth/altitude degrees.
inline double plane_shade(double dzdx_east, double dzdy_north, double azimuth, double altitude) {
  const double d = std::numbers::pi / 180;
  const double nx = -dzdx_east, ny = -dzdy_north, n = std::sqrt(nx * nx + ny * ny + 1);
  const double c = (nx * std::sin(azimuth * d) * std::cos(altitude * d) +
                    ny * std::cos(azimuth * d) * std::cos(altitude * d) + std::sin(altitude * d)) /
                   n;
  return c <= 0 ? 1.0 : 1.0 + 254.0 * c;
}

inline constexpr Rgb kSkyColor{10, 20, 250};

inline Scene flat_sky() { return Scene{.sky_flat = kSkyColor}; }

inline bool is_sky(const Image& img, int c, int r) { return img.at(c, r) == kSkyColor; }

}  // namespace voxel::test
