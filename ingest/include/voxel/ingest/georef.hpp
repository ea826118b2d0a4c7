#pragma once
// Georeferencing of a dataset: WGS 84 longitude/latitude <-> level-0 cell coordinates, through
// the dataset's CRS (manifest "crs".wkt, via GDAL/OGR) and its geotransform (manifest
// "geotransform", GDAL order [x0, dx, 0, y0, 0, dy]; cell (i, j) covers [i, i+1) x [j, j+1)).
// Longitude first, degrees; cells per the camera contract (x east with the column, y south).
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "voxel/render/dataset.hpp"

namespace voxel {

class GeoRef {
 public:
  // Empty when the manifest has no crs/geotransform (a classic map pair, an ungeoreferenced DEM).
  // Throws Error("manifest.geotransform") for an unusable geotransform. Touches no PROJ: the CRS
  // is parsed and its transformations built on the first call that needs them (PROJ opens its
  // database then; a view needs none when the manifest has crs.earth_radius_m), and those calls
  // throw Error("manifest.crs") while the WKT is unusable (check() asks at once).
  static std::optional<GeoRef> from_manifest(const Manifest& manifest);
  // From a CRS (WKT or anything OGRSpatialReference::SetFromUserInput takes, e.g. "EPSG:25833"),
  // a GDAL geotransform and the level-0 size in cells. epsg 0: identified from the CRS if possible.
  // Throws Error("manifest.crs" / "manifest.geotransform") when unusable: builds the CRS now.
  static GeoRef make(const std::string& wkt, const std::array<double, 6>& geotransform, int width, int height,
                     int epsg = 0);
  ~GeoRef();
  GeoRef(GeoRef&&) noexcept;
  GeoRef& operator=(GeoRef&&) noexcept;

  // lon in [-180, 180] (wrapped), lat in [-90, 90]; throws Error("lat"/"lon") outside or when the
  // point cannot be transformed.
  std::array<double, 2> lonlat_to_cells(double lon, double lat) const;
  std::array<double, 2> cells_to_lonlat(double x, double y) const;
  // Grid convergence gamma in degrees at a point: the angle from true north to grid north
  // (the dataset's -y direction), positive clockwise. A true heading h becomes the grid heading
  // h - gamma. Zero for a north-up geographic grid.
  // Computed numerically from the CRS (central difference over 2e-4 degree of latitude), so it is
  // right for any projection and for rotated/flipped geotransforms; matches GeographicLib's UTM
  // gamma to < 1e-6 degree (tested). Thread-safe (all members are).
  double convergence_deg(double lon, double lat) const;
  bool geographic() const;
  // The Earth's radius of curvature for the render's curvature (issue 10), metres: the Gaussian
  // mean radius sqrt(M N) of the CRS's ellipsoid (OGR semi-major axis and flattening) at the
  // dataset's centre latitude. WGS 84: b = 6356752 m at the equator to a^2 / b = 6399594 m at the
  // poles (tests/ingest/earth_radius_test.cpp holds it to GeographicLib's radii of curvature).
  // Ingest stores this value in the manifest (crs.earth_radius_m), which from_manifest returns
  // as is, so a view needs no PROJ.
  double earth_radius_m() const;
  int epsg() const;  // 0 when unknown
  // Builds the CRS and its transformations if not yet; throws Error("manifest.crs") as make does.
  void check() const;
  // Whether earth_radius_m() comes from the manifest (crs.earth_radius_m): no PROJ needed.
  bool earth_radius_known() const;
  // CRS parses this process has done (each opens PROJ; the first one its database): for tests.
  static std::uint64_t projections_built();

 private:
  struct Impl;
  explicit GeoRef(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace voxel
