// GeoRef against GeographicLib (UTM forward and meridian convergence) and at the edges of its
// domain: poles, the antimeridian, flipped grids, bad input.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>
#include <GeographicLib/PolarStereographic.hpp>
#include <GeographicLib/TransverseMercator.hpp>
#include <GeographicLib/UTMUPS.hpp>

#include "voxel/core/error.hpp"
#include "voxel/ingest/georef.hpp"

namespace {

// The Longyearbyen DEM's grid: ETRS89 / UTM 33N, 20 m, origin (502810, 8674030).
voxel::GeoRef longyearbyen_grid() {
  return voxel::GeoRef::make("EPSG:25833", {502810, 20, 0, 8674030, 0, -20}, 1332, 985);
}

TEST(GeoRef, UtmCellsMatchGeographicLibForward) {
  auto g = longyearbyen_grid();
  EXPECT_FALSE(g.geographic());
  EXPECT_EQ(g.epsg(), 25833);
  for (double lat : {77.97, 78.05, 78.13}) {
    for (double lon : {15.13, 15.7, 16.26}) {
      int zone;
      bool north;
      double e, n;
      GeographicLib::UTMUPS::Forward(lat, lon, zone, north, e, n, 33);
      auto c = g.lonlat_to_cells(lon, lat);
      // ETRS89 and WGS 84 differ by < 1 m; GRS80 vs WGS84 ellipsoid by < 1 mm here.
      EXPECT_NEAR(c[0], (e - 502810) / 20, 0.05) << lon << " " << lat;
      EXPECT_NEAR(c[1], (8674030 - n) / 20, 0.05) << lon << " " << lat;
      auto back = g.cells_to_lonlat(c[0], c[1]);
      EXPECT_NEAR(back[0], lon, 1e-9);
      EXPECT_NEAR(back[1], lat, 1e-9);
    }
  }
}

TEST(GeoRef, ConvergenceMatchesGeographicLibTransverseMercator) {
  auto g = longyearbyen_grid();
  const auto& tm = GeographicLib::TransverseMercator::UTM();
  for (double lat : {0.5, 40.0, 78.05, 83.9}) {
    for (double lon : {12.1, 15.0, 15.7, 17.9}) {
      double x, y, gamma, k;
      tm.Forward(15.0, lat, lon, x, y, gamma, k);
      EXPECT_NEAR(g.convergence_deg(lon, lat), gamma, 1e-6) << lon << " " << lat;
    }
  }
  // East of the central meridian in the north, grid north lies clockwise of true north.
  EXPECT_GT(g.convergence_deg(16.2, 78.05), 0.9);
}

// Measured (build/tests/ingest/test_ingest_extremes --gtest_filter='GeoRef.*Pole*', the printed
// lines): worst 7e-10 degree off GeographicLib at and near both poles, in UTM 33N and UPS North.
// The bound leaves room for another PROJ's rounding; the old check (finite) passed any value.
constexpr double kPoleGammaDeg = 1e-8;

// At a pole the meridian of longitude lon reaches the pole at a grid angle of its own: the
// convergence there is GeographicLib's gamma at latitude +-90 (lon - lon0 north, -(lon - lon0)
// south for transverse Mercator; lon - lon0 north, lon0 - lon south for polar stereographic).
// The product differentiates the CRS 2e-4 degree short of the pole.
TEST(GeoRef, ConvergenceAtThePoleMatchesGeographicLibTransverseMercator) {
  auto g = longyearbyen_grid();
  const auto& tm = GeographicLib::TransverseMercator::UTM();
  for (double lat : {90.0, -90.0}) {
    for (double lon : {12.1, 15.7, 17.9}) {
      double x, y, gamma, k;
      tm.Forward(15.0, lat, lon, x, y, gamma, k);
      const double got = g.convergence_deg(lon, lat);
      std::printf("pole gamma at %g %g: %.12g (GeographicLib %.12g)\n", lon, lat, got, gamma);
      EXPECT_NEAR(got, gamma, kPoleGammaDeg) << lon << " " << lat;
    }
  }
}

TEST(GeoRef, ConvergenceAtThePoleMatchesGeographicLibPolarStereographic) {
  // WGS 84 / UPS North (EPSG:32661), a 2 km grid of 1000 x 1000 cells around the pole.
  auto g = voxel::GeoRef::make("EPSG:32661", {1000000, 2000, 0, 3000000, 0, -2000}, 1000, 1000);
  const auto& ups = GeographicLib::PolarStereographic::UPS();
  for (double lat : {90.0, 89.5, 85.0}) {
    for (double lon : {-135.0, 0.5, 15.7, 100.0}) {
      double x, y, gamma, k;
      ups.Forward(true, lat, lon, x, y, gamma, k);
      const double got = g.convergence_deg(lon, lat);
      std::printf("pole gamma at %g %g: %.12g (GeographicLib %.12g)\n", lon, lat, got, gamma);
      EXPECT_NEAR(got, gamma, kPoleGammaDeg) << lon << " " << lat;
    }
  }
}

TEST(GeoRef, SouthUpGridHasConvergence180) {
  auto g = voxel::GeoRef::make("EPSG:4326", {10, 0.01, 0, 40, 0, 0.01}, 100, 100);
  EXPECT_NEAR(std::abs(g.convergence_deg(10.5, 40.5)), 180.0, 1e-6);
}

TEST(GeoRef, GeographicGridNorthUpHasZeroConvergence) {
  auto g = voxel::GeoRef::make("EPSG:4326", {5.74, 0.0083, 0, 50.19, 0, -0.0083}, 95, 90);
  EXPECT_TRUE(g.geographic());
  EXPECT_EQ(g.epsg(), 4326);
  EXPECT_NEAR(g.convergence_deg(6.1, 49.8), 0.0, 1e-9);
  auto c = g.lonlat_to_cells(5.74 + 0.0083 * 10.5, 50.19 - 0.0083 * 20.25);
  EXPECT_NEAR(c[0], 10.5, 1e-9);
  EXPECT_NEAR(c[1], 20.25, 1e-9);
}

TEST(GeoRef, AntimeridianGridTakesTheNearLongitudeBranch) {
  // 179.5E .. 180.5E (= -179.5): a query at -179.9 is 0.6 degree east of the origin.
  auto g = voxel::GeoRef::make("EPSG:4326", {179.5, 0.01, 0, 10, 0, -0.01}, 100, 100);
  auto c = g.lonlat_to_cells(-179.9, 9.5);
  EXPECT_NEAR(c[0], 60.0, 1e-6);
  EXPECT_NEAR(c[1], 50.0, 1e-6);
  auto c2 = g.lonlat_to_cells(180.1, 9.5);  // same meridian written past 180
  EXPECT_NEAR(c2[0], 60.0, 1e-6);
  auto back = g.cells_to_lonlat(60.0, 50.0);
  EXPECT_NEAR(back[0], -179.9, 1e-9);  // wrapped into [-180, 180)
}

TEST(GeoRef, LatitudeOutsideDomainNamesLat) {
  auto g = longyearbyen_grid();
  try {
    g.lonlat_to_cells(15, 91);
    FAIL() << "no error";
  } catch (const voxel::Error& e) {
    EXPECT_EQ(e.subject(), "lat");
  }
  EXPECT_THROW(g.convergence_deg(15, std::nan("")), voxel::Error);
  EXPECT_THROW(g.lonlat_to_cells(INFINITY, 0), voxel::Error);
}

TEST(GeoRef, BadCrsAndGeotransformAreNamed) {
  try {
    voxel::GeoRef::make("this is not a CRS", {0, 1, 0, 0, 0, -1}, 10, 10);
    FAIL() << "no error";
  } catch (const voxel::Error& e) {
    EXPECT_EQ(e.subject(), "manifest.crs");
  }
  try {
    voxel::GeoRef::make("EPSG:4326", {0, 0, 0, 0, 0, 0}, 10, 10);
    FAIL() << "no error";
  } catch (const voxel::Error& e) {
    EXPECT_EQ(e.subject(), "manifest.geotransform");
  }
}

TEST(GeoRef, FromManifestWithoutCrsIsEmpty) {
  voxel::Manifest m;
  m.width = m.height = 10;
  EXPECT_FALSE(voxel::GeoRef::from_manifest(m).has_value());
  m.extra["crs"] = {{"wkt", "EPSG:25833"}, {"epsg", 25833}};
  m.extra["geotransform"] = {502810, 20, 0, 8674030, 0, -20};
  auto g = voxel::GeoRef::from_manifest(m);
  ASSERT_TRUE(g.has_value());
  EXPECT_EQ(g->epsg(), 25833);
  m.extra["geotransform"] = {1, 2, 3};
  EXPECT_THROW(voxel::GeoRef::from_manifest(m), voxel::Error);
}

// from_manifest parses no CRS (PROJ): the first call that needs one does, once, and a CRS that
// cannot be used is named by every such call. The manifest's radius is returned as stored.
TEST(GeoRef, FromManifestBuildsTheCrsOnFirstUse) {
  voxel::Manifest m;
  m.width = 1332;
  m.height = 985;
  m.extra["crs"] = {{"wkt", "EPSG:25833"}, {"epsg", 25833}, {"earth_radius_m", 6390000.5}};
  m.extra["geotransform"] = {502810, 20, 0, 8674030, 0, -20};
  const auto before = voxel::GeoRef::projections_built();
  auto g = voxel::GeoRef::from_manifest(m);
  ASSERT_TRUE(g.has_value());
  EXPECT_TRUE(g->earth_radius_known());
  EXPECT_EQ(g->earth_radius_m(), 6390000.5);
  EXPECT_EQ(g->epsg(), 25833);
  EXPECT_EQ(voxel::GeoRef::projections_built(), before) << "from_manifest parsed the CRS";
  const auto cells = g->lonlat_to_cells(15.6, 78.2);
  EXPECT_EQ(voxel::GeoRef::projections_built(), before + 1);
  (void)g->convergence_deg(15.6, 78.2);
  EXPECT_EQ(voxel::GeoRef::projections_built(), before + 1) << "the CRS is built once";
  const auto eager = longyearbyen_grid().lonlat_to_cells(15.6, 78.2);
  EXPECT_EQ(cells, eager);

  m.extra["crs"].erase("earth_radius_m");
  EXPECT_EQ(voxel::GeoRef::from_manifest(m)->earth_radius_m(), longyearbyen_grid().earth_radius_m());
  m.extra["crs"]["earth_radius_m"] = -1;
  EXPECT_THROW(voxel::GeoRef::from_manifest(m), voxel::Error);

  m.extra["crs"] = {{"wkt", "this is not a CRS"}, {"epsg", 0}};
  auto bad = voxel::GeoRef::from_manifest(m);
  ASSERT_TRUE(bad.has_value());
  for (int i = 0; i < 2; ++i) {
    try {
      bad->check();
      FAIL() << "no error";
    } catch (const voxel::Error& e) {
      EXPECT_EQ(e.subject(), "manifest.crs");
    }
    EXPECT_THROW(bad->lonlat_to_cells(15.6, 78.2), voxel::Error);
  }
}

}  // namespace
