// Geographic keyframes over a real ingested DEM (Longyearbyen, ETRS89 / UTM 33N, 20 m cells):
// geodesic interpolation lands on the geodesic (checked with Vincenty, not GeographicLib), true
// headings become grid headings, an agl path never dips below the ground plus the clearance.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>

#include "dataset_cache.hpp"
#include "flyover_test_util.hpp"
#include "support/vincenty.hpp"
#include "voxel/core/error.hpp"
#include "voxel/flyover/flyover.hpp"
#include "voxel/flyover/flyover_path.hpp"
#include "voxel/ingest/georef.hpp"
#include "voxel/ingest/ingest.hpp"
#include "voxel/render/dataset.hpp"
#include "voxel/render/render.hpp"

using nlohmann::json;

namespace {

std::string dem_path() { return std::string(VOXEL_SHARED_DATA) + "/geotiff/longyearbyen_DEM_1995.tif"; }

class Geographic : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!std::filesystem::exists(dem_path())) return;
    const std::string dir = cached_dataset();
    terrain_ = voxel::open_dataset(dir, std::make_shared<voxel::TileCache>(std::uint64_t(256) << 20));
    georef_ = new std::optional<voxel::GeoRef>(voxel::GeoRef::from_manifest(voxel::read_manifest(dir)));
  }
  static void TearDownTestSuite() {
    terrain_.reset();
    delete georef_;
  }
  static std::string cached_dataset() {
    return flyover_test::cached_ingest("longyearbyen", voxel::IngestOptions{.dem = dem_path()});
  }
  void SetUp() override {
    if (!terrain_) GTEST_SKIP() << "real DEM not found: " << dem_path();
    ASSERT_TRUE(georef_->has_value()) << "the ingested dataset has no georeferencing";
  }
  const voxel::GeoRef* georef() const { return &**georef_; }

  static json spec() {
    return {
        {"fps", 2},
        {"interpolation", "geodesic"},
        {"render", {{"width", 80}, {"height", 50}, {"quality", "fast"}, {"distance", 600}}},
        {"keyframes",
         json::array({{{"t", 0}, {"lat", 78.00}, {"lon", 15.25}, {"alt", 1500}, {"heading", 0}, {"pitch", -10}},
                      {{"t", 30}, {"lat", 78.12}, {"lon", 16.10}, {"alt", 1200}, {"heading", 45}, {"pitch", -10}},
                      {{"t", 50}, {"lat", 78.05}, {"lon", 15.70}, {"alt", 1400}, {"heading", 200}, {"pitch", -5}}})}};
  }

  static inline std::shared_ptr<voxel::Terrain> terrain_;
  static inline std::optional<voxel::GeoRef>* georef_ = nullptr;
};

}  // namespace

// The independent distance the geodesic checks below rest on, against Vincenty's own worked example
// (Flinders Peak to Buninyong on GRS80: 54 972.271 m, azimuth 306 52 05.37, reverse 127 10 25.07).
// Measured (build/tests/flyover/test_flyover --gtest_filter='Geographic.Geodesic*', its printed
// line): worst 1.5e-9 m along the path and 2.7e-10 degree of azimuth, Vincenty and GeographicLib
// agreeing to nanometres on these 10-20 km segments. The bounds leave room for other libm's
// rounding, far below the 0.5 mm either algorithm promises, and far below a 20 m cell.
constexpr double kPathMetres = 1e-6, kPathAzimuthDeg = 1e-8;

TEST(Vincenty, MatchesItsPublishedFlindersPeakExample) {
  auto dms = [](double d, double m, double s) { return d + m / 60 + s / 3600; };
  const auto v = voxel::test::vincenty_inverse(-dms(37, 57, 3.72030), dms(144, 25, 29.52440), -dms(37, 39, 10.15610),
                                               dms(143, 55, 35.38390), 6378137.0, 1 / 298.257222101);
  EXPECT_NEAR(v.s12_m, 54972.271, 0.001);
  EXPECT_NEAR(v.azi1_deg + 360, dms(306, 52, 5.37), 0.01 / 3600);  // published to 0.01 arc second
  EXPECT_NEAR(v.azi2_deg + 180, dms(127, 10, 25.07), 0.01 / 3600);
}

// Each frame of a geodesic segment lies on the geodesic between its keyframes at the fraction of
// its length that its time says, checked with Vincenty's inverse (tests/support/vincenty.hpp), not
// with the GeographicLib steps the product takes: the distance from the first keyframe is
// fraction x length and the azimuth to the frame is the segment's azimuth. An error h across the
// path turns that azimuth by h / distance, so kPathAzimuthDeg is micrometres across the path here.
TEST_F(Geographic, GeodesicFramesLieOnTheGeodesicAtTheirFraction) {
  const auto plan = voxel::plan_flyover(spec(), *terrain_, georef());
  ASSERT_EQ(plan.frames.size(), 101u);
  const json given = spec();
  const auto& keys = given["keyframes"];
  double worst_s = 0, worst_azi = 0;
  for (const auto& f : plan.frames) {
    const int seg = f.t < 30 ? 0 : 1;
    const double t0 = seg == 0 ? 0 : 30, t1 = seg == 0 ? 30 : 50;
    const double lat1 = keys[seg]["lat"], lon1 = keys[seg]["lon"];
    const double lat2 = keys[seg + 1]["lat"], lon2 = keys[seg + 1]["lon"];
    ASSERT_TRUE(f.lat && f.lon);
    const auto whole = voxel::test::vincenty_inverse(lat1, lon1, lat2, lon2);
    const auto part = voxel::test::vincenty_inverse(lat1, lon1, *f.lat, *f.lon);
    const double fraction = (f.t - t0) / (t1 - t0);
    worst_s = std::max(worst_s, std::abs(part.s12_m - fraction * whole.s12_m));
    EXPECT_NEAR(part.s12_m, fraction * whole.s12_m, kPathMetres) << f.index;
    if (fraction > 0) {
      worst_azi = std::max(worst_azi, std::abs(part.azi1_deg - whole.azi1_deg));
      EXPECT_NEAR(part.azi1_deg, whole.azi1_deg, kPathAzimuthDeg) << f.index;
    }
    const auto cells = georef()->lonlat_to_cells(*f.lon, *f.lat);
    EXPECT_NEAR(f.camera.x, cells[0], 1e-6) << f.index;
    EXPECT_NEAR(f.camera.y, cells[1], 1e-6) << f.index;
  }
  std::printf("geodesic frames: worst distance error %.3g m, worst azimuth error %.3g degree\n", worst_s, worst_azi);
  // 20 m cells: 1500 m is 75 cells
  EXPECT_NEAR(plan.frames[0].camera.z, 75, 1e-9);
  EXPECT_NEAR(plan.frames[0].alt_m, 1500, 1e-9);
}

TEST_F(Geographic, TrueHeadingsBecomeGridHeadings) {
  const auto plan = voxel::plan_flyover(spec(), *terrain_, georef());
  const auto& f = plan.frames[0];
  const double gamma = georef()->convergence_deg(15.25, 78.00);
  EXPECT_GT(std::abs(gamma), 0.1);  // east of the central meridian 15 E at 78 N: about 0.24 degrees
  double expected = std::fmod(0 - gamma + 360, 360);
  EXPECT_NEAR(f.camera.heading_deg, expected, 1e-9);
}

TEST_F(Geographic, SpeedUsesGeodesicDistance) {
  json s = spec();
  s["speed"] = 100;
  for (auto& k : s["keyframes"]) k.erase("t");
  const auto plan = voxel::plan_flyover(s, *terrain_, georef());
  const double d = voxel::geodesic_distance_m(78.00, 15.25, 78.12, 16.10);
  EXPECT_NEAR(plan.keyframe_times[1], std::hypot(d, 300) / 100, 1e-9);
}

TEST_F(Geographic, AglPathOverARealDemNeverBelowGroundPlusClearance) {
  json s = spec();
  for (auto& k : s["keyframes"]) {
    k["alt"] = 5;
    k["alt_ref"] = "agl";
  }
  s["clearance"] = {{"min_m", 60}, {"smoothing_m", 400}};
  std::vector<double> times;
  for (int k = 0; k <= 30000; ++k) times.push_back(50.0 * k / 30000);
  const auto samples = voxel::sample_flyover_path(s, *terrain_, georef(), times);
  const double clearance_cells = voxel::metres_to_cells(terrain_->info(), 60);
  double worst = 1e300;
  for (const auto& f : samples) {
    const double ground = voxel::terrain_height_cells(*terrain_, f.camera.x, f.camera.y);
    ASSERT_TRUE(std::isfinite(ground)) << "path left the map at sample " << f.index;
    worst = std::min(worst, f.camera.z - ground - clearance_cells);
  }
  EXPECT_GE(worst, -1e-9);
  EXPECT_LT(worst, 40.0) << "cells: the path hugs the ground, it is not simply high";
}

// Off the map, as `voxel render` allows a camera there: an agl path keeps its clearance over the
// map's ground and, off it, over the dataset's base (min_m), where the renderer draws nothing.
TEST_F(Geographic, KeyframeOffTheMapFliesAboveTheBase) {
  json s = spec();
  s["keyframes"][1]["lat"] = 78.5;  // north of the DEM
  for (auto& k : s["keyframes"]) {
    k["alt"] = 5;
    k["alt_ref"] = "agl";
  }
  s["clearance"] = {{"min_m", 60}, {"smoothing_m", 400}};
  const auto plan = voxel::plan_flyover(s, *terrain_, georef());
  const auto& info = terrain_->info();
  const double clearance_cells = voxel::metres_to_cells(info, 60);
  const double base = voxel::metres_to_cells(info, info.min_m);
  int off = 0, on = 0;
  for (const auto& f : plan.frames) {
    const double ground = voxel::terrain_height_cells(*terrain_, f.camera.x, f.camera.y);
    const double below = std::isfinite(ground) ? ground : base;
    (std::isfinite(ground) ? on : off) += 1;
    EXPECT_GE(f.camera.z - below - clearance_cells, -1e-9) << "frame " << f.index;
  }
  EXPECT_GT(off, 0) << "the path never left the map";
  EXPECT_GT(on, 0);
}

TEST_F(Geographic, CatmullRomOverGeographicKeyframesPassesThem) {
  json s = spec();
  s["interpolation"] = "catmull-rom";
  s["heading"] = "path";
  const auto plan = voxel::plan_flyover(s, *terrain_, georef());
  const auto c = georef()->lonlat_to_cells(16.10, 78.12);
  EXPECT_NEAR(plan.frames[60].camera.x, c[0], 1e-6);  // t = 30 s at 2 fps
  EXPECT_NEAR(plan.frames[60].camera.y, c[1], 1e-6);
}

TEST_F(Geographic, TheLongyearbyenExamplePlans) {
  const std::string path = std::string(VOXEL_SOURCE_DIR) + "/config/flyover/longyearbyen_valley.json";
  std::ifstream in(path);
  ASSERT_TRUE(in) << path;
  const json spec = voxel::parse_flyover_json(std::string(std::istreambuf_iterator<char>(in), {}), path);
  const auto plan = voxel::plan_flyover(spec, *terrain_, georef());
  EXPECT_GT(plan.frames.size(), 100u);
  for (const auto& f : plan.frames) EXPECT_GE(f.alt_m, f.ground_m + 80 - 1e-6) << f.index;
}

TEST(DemoSpec, TheRmnpDemoPlansOnTheShippedData) {
  const std::string dem = std::string(VOXEL_SOURCE_DIR) + "/data/rmnp_dem.tif";
  const std::string rgb = std::string(VOXEL_SOURCE_DIR) + "/data/rmnp_rgb.tif";
  if (!std::filesystem::exists(dem)) GTEST_SKIP() << "shipped demo DEM not found: " << dem;
  flyover_test::ScratchDir dir("rmnp");
  voxel::IngestOptions o{.dem = dem, .imagery = {rgb}, .out = (dir.path / "rmnp").string()};
  voxel::ingest(o);
  const auto terrain = voxel::open_dataset(o.out, std::make_shared<voxel::TileCache>(std::uint64_t(64) << 20));
  const auto georef = voxel::GeoRef::from_manifest(voxel::read_manifest(o.out));
  ASSERT_TRUE(georef.has_value());
  const std::string path = std::string(VOXEL_SOURCE_DIR) + "/config/flyover/demo_rmnp.json";
  std::ifstream in(path);
  const json spec = voxel::parse_flyover_json(std::string(std::istreambuf_iterator<char>(in), {}), path);
  const auto plan = voxel::plan_flyover(spec, *terrain, &*georef);
  ASSERT_EQ(plan.frames.size(), 289u);  // 12 s at 24 fps, both ends
  const auto summit = georef->lonlat_to_cells(-105.6151, 40.2549);
  for (const auto& f : plan.frames) {
    EXPECT_GE(f.alt_m, f.ground_m + 300 - 1e-6) << f.index;
    // looking at the summit: it is straight ahead
    const double dx = summit[0] - f.camera.x, dy = summit[1] - f.camera.y;
    const double heading = std::fmod(std::atan2(dx, -dy) * 180 / std::numbers::pi + 360, 360);
    EXPECT_NEAR(f.camera.heading_deg, heading, 1e-9) << f.index;
  }
}
