// Baked hillshade: exact on planes, equal to `gdaldem hillshade` (run here) on a real DEM, and
// cast shadows behind a step.
#include <cmath>
#include <numbers>

#include "ingest_test_support.hpp"

namespace {

using namespace ingest_test;

class Hillshade : public Scratch {};

voxel::IngestOptions shade_options(const std::string& dem, const std::string& out) {
  return voxel::IngestOptions{.dem = dem, .out = out, .color = voxel::ColorMode::shade};
}

TEST_F(Hillshade, PlaneOfKnownSlopeGivesTheExactShadeEverywhere) {
  // z = 0.3 * east + 0.2 * north (metres) on a 10 m UTM grid; row j is 10 m further south.
  const std::string dem = path("plane.tif");
  write_dem(dem, 40, 30, {500000, 10, 0, 8000000, 0, -10}, "EPSG:32633",
            [](int i, int j) { return 100 + 0.3 * (10 * i) + 0.2 * (-10 * j); });
  struct Case {
    voxel::HillshadeAlgorithm alg;
    double az, alt, z;
  };
  for (Case c : {Case{voxel::HillshadeAlgorithm::horn, 315, 45, 1}, Case{voxel::HillshadeAlgorithm::horn, 120, 30, 2},
                 Case{voxel::HillshadeAlgorithm::zevenbergen_thorne, 200, 60, 1},
                 Case{voxel::HillshadeAlgorithm::horn, 250, 10, 1}}) {
    auto o = shade_options(dem, path("plane_ds"));
    o.hillshade = c.alg;
    o.azimuth = c.az;
    o.altitude = c.alt;
    o.z_factor = c.z;
    o.force = true;
    voxel::ingest(o);
    const double expect = plane_shade(0.3, 0.2, c.az, c.alt, c.z);
    auto grey = DatasetReader(o.out).color0();
    for (int j = 0; j < grey.h; ++j)
      for (int i = 0; i < grey.w; ++i)
        ASSERT_LE(std::abs(grey.at(i, j) - expect), 0.5 + 1e-6) << "az " << c.az << " at " << i << "," << j;
  }
}

TEST_F(Hillshade, FlatGroundIsOnePlus254SinAltitude) {
  const std::string dem = path("flat.tif");
  write_dem(dem, 20, 20, {0, 5, 0, 0, 0, -5}, "EPSG:32632", [](int, int) { return -12.5; });
  auto o = shade_options(dem, path("flat_ds"));
  o.altitude = 30;
  auto r = voxel::ingest(o);
  EXPECT_DOUBLE_EQ(r.min_m, -12.5);
  auto grey = DatasetReader(o.out).color0();
  for (double v : grey.v) EXPECT_EQ(v, std::round(1 + 254 * 0.5));
}

struct GdaldemCase {
  voxel::HillshadeAlgorithm alg;
  const char* gdaldem_flags;
  double az, alt, z;
};

class HillshadeVsGdaldem : public Scratch, public ::testing::WithParamInterface<GdaldemCase> {};

TEST_P(HillshadeVsGdaldem, LongyearbyenInteriorWithinOneGreyLevel) {
  const std::string src = shared_geotiff("longyearbyen_DEM_1995.tif");
  SKIP_WITHOUT_SHARED(src);
  const auto c = GetParam();
  char cmd[512], az[32] = "";
  if (c.alg != voxel::HillshadeAlgorithm::multidirectional)
    std::snprintf(az, sizeof az, "-az %g", c.az);  // gdaldem refuses both
  std::snprintf(cmd, sizeof cmd, "gdaldem hillshade -q %s %s -alt %g -z %g '%s' '%s'", c.gdaldem_flags, az, c.alt, c.z,
                src.c_str(), path("gdaldem.tif").c_str());
  ASSERT_EQ(run_command(cmd), 0) << cmd;
  auto theirs = read_band(path("gdaldem.tif"));
  ASSERT_EQ(theirs.w, 1332);

  auto o = shade_options(src, path("ours"));
  o.hillshade = c.alg;
  o.azimuth = c.az;
  o.altitude = c.alt;
  o.z_factor = c.z;
  voxel::ingest(o);
  auto ours = DatasetReader(o.out).color0();
  ASSERT_EQ(ours.w, theirs.w);
  ASSERT_EQ(ours.h, theirs.h);
  int worst = 0;
  long differing = 0;
  for (int j = 1; j < ours.h - 1; ++j)
    for (int i = 1; i < ours.w - 1; ++i) {
      const int d = int(std::abs(ours.at(i, j) - theirs.at(i, j)));
      worst = std::max(worst, d);
      differing += d != 0;
    }
  EXPECT_LE(worst, 1) << cmd;
  RecordProperty("differing_pixels", std::to_string(differing));
  std::printf("[ gdaldem ] %s: max |diff| %d, %ld of %d interior pixels differ\n", cmd, worst, differing,
              (ours.w - 2) * (ours.h - 2));
}

INSTANTIATE_TEST_SUITE_P(
    Algorithms, HillshadeVsGdaldem,
    ::testing::Values(GdaldemCase{voxel::HillshadeAlgorithm::horn, "", 315, 45, 1},
                      GdaldemCase{voxel::HillshadeAlgorithm::zevenbergen_thorne, "-alg ZevenbergenThorne", 120, 30, 2},
                      GdaldemCase{voxel::HillshadeAlgorithm::multidirectional, "-multidirectional", 315, 45, 1},
                      GdaldemCase{voxel::HillshadeAlgorithm::multidirectional, "-multidirectional", 315, 25, 3}));

TEST_F(Hillshade, ConeIsLitOnTheSunSideAndMatchesItsPlaneShade) {
  // Cone of slope 0.5 around the centre of a 10 m grid; sun from the north-west.
  const int n = 101;
  const std::string dem = path("cone.tif");
  write_dem(dem, n, n, {0, 10, 0, 0, 0, -10}, "EPSG:32633",
            [&](int i, int j) { return 1000 - 0.5 * 10 * std::hypot(i - 50.0, j - 50.0); });
  auto o = shade_options(dem, path("cone_ds"));
  voxel::ingest(o);
  auto grey = DatasetReader(o.out).color0();
  EXPECT_GT(grey.at(30, 30), grey.at(70, 70) + 100);  // NW flank bright, SE flank dark
  // Away from the apex the cone is locally a plane: east gradient -0.5 cos(t), north 0.5 sin(t).
  int worst = 0;
  for (int j = 5; j < n - 5; j += 7)
    for (int i = 5; i < n - 5; i += 7) {
      const double dx = i - 50.0, dy = j - 50.0, r = std::hypot(dx, dy);
      if (r < 10) continue;
      const double expect = plane_shade(-0.5 * dx / r, 0.5 * dy / r, 315, 45);
      worst = std::max(worst, int(std::abs(grey.at(i, j) - expect) + 0.5));
    }
  EXPECT_LE(worst, 3);  // Horn's 3 x 3 kernel on a curved surface: a few grey levels at r >= 10
}

TEST_F(Hillshade, StepCastsAShadowAsLongAsItsHeightOverTanAltitude) {
  // A 100 m step up at column 50 (10 m cells); sun in the east, 45 degrees up: the low ground west
  // of the step is in shadow for about 100 m / tan(45) = 10 cells (columns 41-49 with bilinear
  // heights between sample centres).
  const std::string dem = path("step.tif");
  write_dem(dem, 100, 20, {0, 10, 0, 0, 0, -10}, "EPSG:32633", [](int i, int) { return i >= 50 ? 100.0 : 0.0; });
  auto o = shade_options(dem, path("step_ds"));
  o.azimuth = 90;
  o.altitude = 45;
  o.shadows = true;
  voxel::ingest(o);
  auto grey = DatasetReader(o.out).color0();
  const double flat = std::round(1 + 254 * std::sin(45 * std::numbers::pi / 180));
  EXPECT_EQ(grey.at(20, 10), flat);  // far from the wall: lit
  EXPECT_EQ(grey.at(70, 10), flat);  // on top: lit
  EXPECT_EQ(grey.at(44, 10), std::round(0.5 * (1 + 254 * std::sin(45 * std::numbers::pi / 180))));  // shadowed
  EXPECT_EQ(grey.at(38, 10), flat);  // 120 m from the top of the step: the sun line clears it
  o.shadows = false;
  o.force = true;
  voxel::ingest(o);
  EXPECT_EQ(DatasetReader(o.out).color0().at(44, 10), flat);  // the same sample without --shadows
}

}  // namespace

namespace {

using namespace ingest_test;

class Streaming : public Scratch {};

// The pipeline works in strips of one tile row with halo rows; the result must not depend on
// where the strips are cut: 16-row strips against one 512-row strip, with shadows that cross
// several strip boundaries (sun in the north over a plateau) and with the periodic wrap.
TEST_F(Streaming, StripsGiveTheSameDatasetAsOneStrip) {
  const std::string dem = path("plateau.tif");
  write_dem(dem, 70, 90, {0, 10, 0, 0, 0, -10}, "EPSG:32633",
            [](int i, int j) { return (j < 30 ? 100.0 : 0.0) + 5 * std::sin(i * 0.3) + 3 * std::cos(j * 0.2); });
  for (bool periodic : {false, true}) {
    voxel::IngestOptions o{.dem = dem,
                           .out = path("small"),
                           .tile = 16,
                           .periodic = periodic,
                           .azimuth = 10,
                           .altitude = 40,
                           .shadows = true,
                           .force = true};
    voxel::ingest(o);
    o.tile = 512;
    o.out = path("one");
    voxel::ingest(o);
    DatasetReader small(path("small")), one(path("one"));
    EXPECT_EQ(small.heights0().v, one.heights0().v) << "periodic " << periodic;
    for (int ch = 0; ch < 3; ++ch) EXPECT_EQ(small.color0(ch).v, one.color0(ch).v) << "periodic " << periodic;
    if (!periodic) {
      // The plateau's shadow falls on rows 30.. (crossing the strip boundary at row 32).
      const auto c = one.color0(0);
      EXPECT_LT(c.at(35, 34), 0.6 * c.at(35, 60)) << "row 34 should be in shadow";
    }
  }
}

}  // namespace
