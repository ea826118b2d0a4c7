// GeoRef::earth_radius_m (issue 10): the Gaussian mean radius sqrt(M N) of the CRS's own ellipsoid
// at the dataset's centre, held against GeographicLib's radii of curvature for WGS 84, GRS 80, the
// Airy 1830 ellipsoid of the British grid and a sphere; and the curvature drop the renderer makes
// of it.
#include <cmath>

#include <gtest/gtest.h>
#include <GeographicLib/Ellipsoid.hpp>

#include "voxel/ingest/georef.hpp"
#include "voxel/render/render.hpp"

namespace {

double gaussian_radius(const GeographicLib::Ellipsoid& e, double lat) {
  return std::sqrt(e.MeridionalCurvatureRadius(lat) * e.TransverseCurvatureRadius(lat));
}

// A 100 x 100 WGS 84 lon/lat grid of 0.01 degree centred on (lon, lat).
voxel::GeoRef wgs84_grid_at(double lon, double lat) {
  return voxel::GeoRef::make("EPSG:4326", {lon - 0.5, 0.01, 0, lat + 0.5, 0, -0.01}, 100, 100);
}

}  // namespace

TEST(EarthRadius, Wgs84MatchesGeographicLibFromTheEquatorToThePole) {
  const auto& wgs84 = GeographicLib::Ellipsoid::WGS84();
  for (double lat : {0.0, 30.0, 45.0, 60.0, 78.0, 89.0}) {
    auto g = wgs84_grid_at(15, lat);
    EXPECT_NEAR(g.earth_radius_m(), gaussian_radius(wgs84, lat), 1e-3) << lat;
  }
  // The known values: b = 6356752.314 m at the equator, a^2 / b = 6399593.626 m at the poles.
  EXPECT_NEAR(wgs84_grid_at(0, 0).earth_radius_m(), 6356752.314, 1e-3);
  auto polar = voxel::GeoRef::make("EPSG:4326", {-180, 0.01, 0, 90, 0, -0.01}, 100, 100);  // centre 89.5 N
  EXPECT_NEAR(polar.earth_radius_m(), gaussian_radius(wgs84, 89.5), 1e-3);
  EXPECT_NEAR(polar.earth_radius_m(), 6399593.626, 5);
}

TEST(EarthRadius, IsTakenAtTheCentreOfAProjectedGrid) {
  // ETRS89 / UTM 33N (GRS 80): the Longyearbyen grid, centre near 78.1 N.
  auto g = voxel::GeoRef::make("EPSG:25833", {502810, 20, 0, 8674030, 0, -20}, 1332, 985);
  const auto centre = g.cells_to_lonlat(1332 / 2.0, 985 / 2.0);
  const GeographicLib::Ellipsoid grs80(6378137, 1 / 298.257222101);
  EXPECT_NEAR(g.earth_radius_m(), gaussian_radius(grs80, centre[1]), 1e-3);
}

TEST(EarthRadius, UsesTheCrsEllipsoidNotWgs84) {
  // OSGB 1936 / British National Grid: Airy 1830 (a = 6377563.396 m, 1/f = 299.3249646), 10 km
  // cells around (400 km E, 400 km N), about 53.5 N. Its latitude is WGS 84's within 5 arcseconds:
  // 0.3 m of radius.
  auto g = voxel::GeoRef::make("EPSG:27700", {350000, 10000, 0, 450000, 0, -10000}, 10, 10);
  const double lat = g.cells_to_lonlat(5, 5)[1];
  const GeographicLib::Ellipsoid airy(6377563.396, 1 / 299.3249646);
  EXPECT_NEAR(g.earth_radius_m(), gaussian_radius(airy, lat), 1.0);
  // Airy's is smaller than WGS 84's by ~ 0.6 km here: the ellipsoid is really the CRS's.
  EXPECT_GT(gaussian_radius(GeographicLib::Ellipsoid::WGS84(), lat) - g.earth_radius_m(), 400);
}

TEST(EarthRadius, ASphereHasItsRadiusEverywhere) {
  const std::string sphere = "+proj=longlat +R=6371000 +no_defs +type=crs";
  for (double lat : {0.0, 45.0, 80.0}) {
    auto g = voxel::GeoRef::make(sphere, {10, 0.01, 0, lat + 0.5, 0, -0.01}, 100, 100);
    EXPECT_NEAR(g.earth_radius_m(), 6371000, 1e-6) << lat;
  }
}

TEST(EarthRadius, CurvatureDropsGroundBySSquaredOverTwoRPrime) {
  // The renderer's curvature with the radius of a 30 m UTM grid: at s = 10 km the ground drops
  // s^2 (1 - K) / (2 R) metres (6.81 m for K = 0.13 and R = 6389 km at 60 N), in cells of z.
  auto g = voxel::GeoRef::make("EPSG:32633", {350000, 30, 0, 6660000, 0, -30}, 1000, 1000);
  voxel::Scene scene{.earth_radius_m = g.earth_radius_m()};
  voxel::TerrainInfo info;
  info.cell_size_m = 30;
  info.georeferenced = true;
  const double s_m = 10000, s_cells = s_m / info.cell_size_m;
  for (double k : {0.13, 0.0, -0.5}) {
    scene.refraction = k;
    const double drop_m = voxel::curvature_per_cell2(scene, info) * s_cells * s_cells * info.cell_size_m;
    EXPECT_NEAR(drop_m, s_m * s_m * (1 - k) / (2 * g.earth_radius_m()), 1e-9) << k;
  }
  scene.refraction = 0.13;
  EXPECT_NEAR(voxel::curvature_per_cell2(scene, info) * s_cells * s_cells * 30, 6.81, 0.01);
  // Exaggeration scales z, so the drop in cells scales with it.
  scene.vertical_exaggeration = 3;
  const double k3 = voxel::curvature_per_cell2(scene, info);
  scene.vertical_exaggeration = 1;
  EXPECT_NEAR(k3, 3 * voxel::curvature_per_cell2(scene, info), 1e-18);
  // Off when turned off, and by default for a dataset without a CRS.
  scene.curvature = false;
  EXPECT_EQ(voxel::curvature_per_cell2(scene, info), 0);
  scene.curvature.reset();
  info.georeferenced = false;
  EXPECT_EQ(voxel::curvature_per_cell2(scene, info), 0);
}
