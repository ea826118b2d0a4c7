// Geographic DEMs: warped to the UTM zone of their centre, with slopes that are right in metres
// at 80 degrees north (where `gdaldem -s 111120` is far off), across the antimeridian, and the
// real RMNP DEM draped with its imagery.
#include <GeographicLib/Geodesic.hpp>
#include <GeographicLib/UTMUPS.hpp>

#include "ingest_test_support.hpp"
#include "voxel/ingest/georef.hpp"

namespace {

using namespace ingest_test;

class Geographic : public Scratch {};

TEST_F(Geographic, At80NorthSlopesAreMetricUnlikeGdaldemWith111120) {
  // Heights form a plane in metres: 0.25 m/m east, 0.1 m/m north, in UTM 33N coordinates
  // computed with GeographicLib. Source grid: 0.004 deg x 0.0008 deg, about 76 m x 89 m here.
  const double lon0 = 15.0, lat0 = 80.2, dlon = 0.004, dlat = 0.0008;
  const int w = 120, h = 100;
  double e0, n0;
  {
    int zone;
    bool north;
    GeographicLib::UTMUPS::Forward(lat0, lon0, zone, north, e0, n0, 33);
  }
  auto height = [&](int i, int j) {
    int zone;
    bool north;
    double e, n;
    GeographicLib::UTMUPS::Forward(lat0 - (j + 0.5) * dlat, lon0 + (i + 0.5) * dlon, zone, north, e, n, 33);
    return 500 + 0.25 * (e - e0) + 0.1 * (n - n0);
  };
  const std::string dem = path("arctic.tif");
  write_dem(dem, w, h, {lon0, dlon, 0, lat0, 0, -dlat}, "EPSG:4326", height);
  voxel::IngestOptions o{.dem = dem, .out = path("ds"), .color = voxel::ColorMode::shade};
  voxel::ingest(o);
  DatasetReader ds(o.out);
  EXPECT_EQ(ds.m.extra["georeferencing"]["method"], "warped");
  EXPECT_EQ(ds.m.extra["crs"]["epsg"], 32633);

  // The east spacing on the ground from GeographicLib's geodesic, against the 111120 m/degree
  // constant: at 80N it is about 5.8 times shorter.
  const auto& geod = GeographicLib::Geodesic::WGS84();
  double east_m;
  geod.Inverse(80.16, lon0, 80.16, lon0 + dlon, east_m);
  EXPECT_LT(east_m * 5, dlon * 111120);

  const double expect = plane_shade(0.25, 0.1, 315, 45);
  auto grey = ds.color0();
  int worst = 0;
  for (int j = 10; j < grey.h - 10; ++j)
    for (int i = 10; i < grey.w - 10; ++i) worst = std::max(worst, int(std::abs(grey.at(i, j) - expect) + 0.5));
  EXPECT_LE(worst, 1);  // UTM convergence here (0.24 deg) and the bilinear warp cost < 1 grey level

  ASSERT_EQ(run_command("gdaldem hillshade -q -s 111120 '" + dem + "' '" + path("gdaldem.tif") + "'"), 0);
  auto theirs = read_band(path("gdaldem.tif"));
  const double gdaldem_centre = theirs.at(w / 2, h / 2);
  EXPECT_GT(std::abs(gdaldem_centre - expect), 10) << "gdaldem -s 111120 " << gdaldem_centre << " vs " << expect;
  std::printf("[ 80N ] true plane shade %.1f, ours within %d, gdaldem -s 111120 gives %.0f\n", expect, worst,
              gdaldem_centre);
}

TEST_F(Geographic, DemAcrossTheAntimeridianIsOneCompactGrid) {
  // 179.7E .. 180.3E (written with longitudes past 180), 16.5S .. 17S; heights linear in lon/lat.
  const std::string dem = path("fiji.tif");
  write_dem(dem, 120, 100, {179.7, 0.005, 0, -16.5, 0, -0.005}, "EPSG:4326", [](int i, int j) {
    const double lon = 179.7 + (i + 0.5) * 0.005, lat = -16.5 - (j + 0.5) * 0.005;
    return 1000 + 2000 * (lon - 179.7) + 500 * (lat + 16.5);
  });
  voxel::IngestOptions o{.dem = dem, .out = path("ds")};
  auto r = voxel::ingest(o);
  DatasetReader ds(o.out);
  const int epsg = ds.m.extra["crs"]["epsg"];
  EXPECT_TRUE(epsg == 32701 || epsg == 32760) << epsg;
  EXPECT_LT(r.width, 200);  // about 64 km wide: not a raster spanning the globe
  EXPECT_LT(double(r.voids_filled), 0.2 * r.width * r.height);
  auto geo = voxel::GeoRef::from_manifest(ds.m);
  ASSERT_TRUE(geo.has_value());
  // East of the antimeridian, -179.85 = 180.15.
  for (double lon : {179.8, 179.95, -179.95, -179.85, -179.75}) {
    const double lat = -16.75;
    auto c = geo->lonlat_to_cells(lon, lat);
    const double unwrapped = lon < 0 ? lon + 360 : lon;
    const double expect = 1000 + 2000 * (unwrapped - 179.7) + 500 * (lat + 16.5);
    EXPECT_NEAR(ds.metres(0, int(c[0]), int(c[1])), expect, 15.0) << lon;  // one cell ~ 7 m of height change
  }
}

TEST_F(Geographic, BeyondEightyFourNorthGoesToPolarStereographicUps) {
  // GeographicLib's StandardZone gives UPS above 84N: EPSG:32661. Heights linear in latitude.
  const std::string dem = path("ups.tif");
  write_dem(dem, 80, 60, {10, 0.05, 0, 86, 0, -0.01}, "EPSG:4326",
            [](int, int j) { return 100 + 2000 * (86 - (j + 0.5) * 0.01 - 85.4); });
  voxel::IngestOptions o{.dem = dem, .out = path("ds")};
  voxel::ingest(o);
  DatasetReader ds(o.out);
  EXPECT_EQ(ds.m.extra["crs"]["epsg"], 32661);
  auto geo = voxel::GeoRef::from_manifest(ds.m);
  ASSERT_TRUE(geo.has_value());
  for (double lat : {85.5, 85.7, 85.9}) {
    const auto c = geo->lonlat_to_cells(12, lat);
    EXPECT_NEAR(ds.metres(0, int(c[0]), int(c[1])), 100 + 2000 * (lat - 85.4), 25.0) << lat;  // ~1 cell of slope
  }
}

TEST_F(Geographic, RmnpDemDrapedWithItsImageryEqualsGdalwarpTimesShade) {
  const std::string dem = shared_geotiff("rmnp_dem.tif"), img = shared_geotiff("rmnp_rgb.tif");
  SKIP_WITHOUT_SHARED(dem);
  voxel::IngestOptions o{.dem = dem, .imagery = {img}, .out = path("color")};
  o.grid_from = voxel::GridFrom::dem;  // the shade below is on the DEM's grid (issue 26: else the imagery's)
  voxel::ingest(o);
  o.imagery.clear();
  o.out = path("shade");
  o.color = voxel::ColorMode::shade;
  voxel::ingest(o);
  DatasetReader color(path("color")), shade(path("shade"));
  EXPECT_EQ(color.m.extra["crs"]["epsg"], 32613);
  ASSERT_EQ(color.m.extra["sources"].size(), 2u);
  EXPECT_EQ(color.m.extra["sources"][1]["sha256"], "41aa27f0713e849ae57972dfb7ae7dfe3933b44026959c25b3f8456724f3f3d6");
  // An independent gdalwarp of the imagery onto the dataset's grid.
  const auto& gt = color.m.extra["geotransform"];
  const double x0 = gt[0], dx = gt[1], y0 = gt[3], dy = gt[5];
  char cmd[1024];
  std::snprintf(cmd, sizeof cmd,
                "gdalwarp -q -t_srs EPSG:32613 -r bilinear -et 0 -te %.10f %.10f %.10f %.10f -ts %d %d '%s' '%s'", x0,
                y0 + dy * color.m.height, x0 + dx * color.m.width, y0, color.m.width, color.m.height, img.c_str(),
                path("warped.tif").c_str());
  ASSERT_EQ(run_command(cmd), 0) << cmd;
  const auto grey = shade.color0();
  int checked = 0, worst = 0;
  for (int ch = 0; ch < 3; ++ch) {
    auto ours = color.color0(ch);
    auto warped = read_band(path("warped.tif"), ch + 1);
    for (int j = 5; j < ours.h - 5; j += 3)
      for (int i = 5; i < ours.w - 5; i += 3) {
        if (warped.at(i, j) >= 250) continue;  // nodata 255 and its bilinear neighbourhood
        const double expect = warped.at(i, j) * grey.at(i, j) / 255.0;
        worst = std::max(worst, int(std::abs(ours.at(i, j) - expect) + 0.5));
        ++checked;
      }
  }
  EXPECT_GT(checked, 3000);
  EXPECT_LE(worst, 2);
}

TEST_F(Geographic, LuxembourgOutsideItsBorderStaysNodataEvenWithALargeFillDistance) {
  const std::string dem = shared_geotiff("luxembourg_elev.tif");
  SKIP_WITHOUT_SHARED(dem);
  voxel::IngestOptions o{.dem = dem, .out = path("ds")};
  o.fill_distance = 1000;  // would reach every void: the outside is not enclosed, so none is filled
  auto r = voxel::ingest(o);
  EXPECT_GE(r.nodata_samples, 3000);  // 46 % of the source grid is outside the border
  EXPECT_GE(r.min_m, 141 - 1e-3);
  EXPECT_LE(r.max_m, 547 + 1e-3);
  EXPECT_EQ(DatasetReader(o.out).m.voids_filled, r.voids_filled);
  EXPECT_EQ(r.manifest["fill"]["enclosed_voids"], r.voids_filled);  // every enclosed void is in reach
}

}  // namespace
