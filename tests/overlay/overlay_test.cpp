// Overlays (issue 29), golden-free: positions and lengths against the camera contract's own
// analytic answers, and the drawing checked where the geometry says it is.
#include <gtest/gtest.h>

#include <GeographicLib/TransverseMercator.hpp>
#include <cmath>
#include <filesystem>

#include "support/temp_dir.hpp"
#include "support/test_terrain.hpp"
#include "voxel/core/error.hpp"
#include "voxel/core/look_at.hpp"
#include "voxel/ingest/georef.hpp"
#include "voxel/ingest/ingest.hpp"
#include "voxel/overlay/overlay.hpp"
#include "voxel/render/dataset.hpp"
#include "voxel/render/render.hpp"

namespace {

using voxel::Camera;
using voxel::Scene;
namespace ov = voxel::overlay;

voxel::RenderOutput render_with_depth(const voxel::Terrain& t, const Camera& c, const Scene& s, const char* q) {
  voxel::RenderOptions o;
  o.want_depth = true;
  return voxel::render(t, c, s, voxel::quality_preset(q), o);
}

bool white(const voxel::Image& im, int x, int y) {
  const std::uint8_t* p = &im.rgb[(std::size_t(y) * im.width + x) * 3];
  return p[0] == 255 && p[1] == 255 && p[2] == 255;
}

// The shipped RMNP DEM, ingested once for the suite.
class OverlayRmnp : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::string dem = std::string(VOXEL_SOURCE_DIR) + "/data/rmnp_dem.tif";
    if (!std::filesystem::exists(dem)) return;
    dir_ = new voxel::test::TempDir();
    voxel::IngestOptions o{.dem = dem, .out = *dir_ / "rmnp"};
    voxel::ingest(o);
    terrain_ = voxel::open_dataset(o.out, std::make_shared<voxel::TileCache>(std::uint64_t(64) << 20));
    georef_ = new voxel::GeoRef(*voxel::GeoRef::from_manifest(voxel::read_manifest(o.out)));
  }
  static void TearDownTestSuite() {
    delete georef_;
    terrain_.reset();
    delete dir_;
  }
  void SetUp() override {
    if (!terrain_) GTEST_SKIP() << "data/rmnp_dem.tif not found";
  }
  static voxel::test::TempDir* dir_;
  static std::shared_ptr<voxel::Terrain> terrain_;
  static voxel::GeoRef* georef_;
};
voxel::test::TempDir* OverlayRmnp::dir_ = nullptr;
std::shared_ptr<voxel::Terrain> OverlayRmnp::terrain_;
voxel::GeoRef* OverlayRmnp::georef_ = nullptr;

TEST_F(OverlayRmnp, ALabelAtTheSummitLandsOnTheSummitsProjection) {
  // The highest cell centre of the dataset, and its latitude/longitude by the manifest's transform.
  const voxel::TerrainInfo& info = terrain_->info();
  double best = -1e300, sx = 0, sy = 0;
  for (int j = 0; j < info.height; ++j)
    for (int i = 0; i < info.width; ++i) {
      const double z = voxel::terrain_height_cells(*terrain_, i + 0.5, j + 0.5);
      if (z > best) best = z, sx = i + 0.5, sy = j + 0.5;
    }
  const auto ll = georef_->cells_to_lonlat(sx, sy);
  const auto cells = georef_->lonlat_to_cells(ll[0], ll[1]);  // what a front end does with "TEXT@LAT,LON"
  // A camera 40 cells south-east of the summit and above it, looking straight at it: the contract
  // puts the point it looks at on the image's centre (W/2, H/2), whatever the heading and pitch.
  Camera c;
  c.width = 480;
  c.height = 320;
  c.fov_deg = 60;
  c.distance = 400;
  c.x = sx + 30;
  c.y = sy + 26;
  c.z = best + 8;
  const voxel::LookAngles a = voxel::look_at_angles(sx - c.x, sy - c.y, best - c.z);
  c.heading_deg = a.heading_deg;
  c.pitch_deg = a.pitch_deg;
  Scene scene;
  scene.curvature = false;  // the look-at is straight; the label's point then is too
  auto out = render_with_depth(*terrain_, c, scene, "high");
  ov::Spec spec;
  spec.labels = {{"Summit", cells[0], cells[1]}};
  const ov::Geometry g = ov::apply(out.image, *terrain_, c, scene, out.depth, spec);
  ASSERT_EQ(g.labels.size(), 1u);
  EXPECT_NEAR(g.labels[0].column, c.width / 2.0, 2.0);
  EXPECT_NEAR(g.labels[0].row, c.height / 2.0, 2.0);
  EXPECT_TRUE(g.labels[0].visible) << "a summit is not occluded";
  // The leader line goes up from the point: white pixels straight above it.
  const int unit = std::max(9, c.height / 32);
  EXPECT_TRUE(white(out.image, int(g.labels[0].column), int(g.labels[0].row) - 2 * unit));
}

TEST_F(OverlayRmnp, TheNorthArrowPointsToTrueNorthByTheUtmConvergence) {
  const int epsg = georef_->epsg();
  if (epsg < 32601 || epsg > 32660) GTEST_SKIP() << "the ingested CRS is EPSG " << epsg << ", not UTM north";
  const int zone = epsg - 32600;
  const voxel::TerrainInfo& info = terrain_->info();
  Camera c;
  c.x = info.width * 0.2;  // off the dataset's centre: a convergence that is not ~0
  c.y = info.height * 0.3;
  c.heading_deg = 37;
  const auto ll = georef_->cells_to_lonlat(c.x, c.y);
  double e = 0, n = 0, gamma = 0, k = 0;
  GeographicLib::TransverseMercator::UTM().Forward(zone * 6.0 - 183, ll[1], ll[0], e, n, gamma, k);
  ASSERT_GT(std::abs(gamma), 0.05) << "pick a camera farther from the central meridian";
  ov::Spec spec;
  spec.north_arrow = true;
  spec.convergence_deg = georef_->convergence_deg(ll[0], ll[1]);
  const voxel::DepthImage depth(c.width, c.height);
  const ov::Geometry g = ov::layout(*terrain_, c, Scene{}, depth, spec);
  ASSERT_TRUE(g.north_deg);
  // Grid north is gamma clockwise from true north; the view's true heading is 37 + gamma, so true
  // north lies at -(37 + gamma) from the image's up.
  EXPECT_NEAR(*g.north_deg, -(37 + gamma), 1e-4);
}

// Flat ground with a 4-cell wall 60 m high across it; the camera stands south of it, low.
TEST(OverlayOcclusion, ALabelBehindARidgeIsHiddenAndOneInFrontIsShown) {
  const auto t = voxel::test::wall_terrain(200, 200, 100, 4, 60);
  Camera c;
  c.x = 100;
  c.y = 180;
  c.z = 10;
  c.width = 320;
  c.height = 240;
  c.distance = 300;
  Scene scene;
  auto out = render_with_depth(*t, c, scene, "balanced");
  ov::Spec spec;
  spec.labels = {{"behind", 100, 60}, {"front", 100, 150}, {"beside-behind", 60, 40}};
  ov::Geometry g = ov::apply(out.image, *t, c, scene, out.depth, spec);
  ASSERT_EQ(g.labels.size(), 3u);
  for (const auto& l : g.labels) EXPECT_TRUE(l.in_view) << l.text;
  EXPECT_FALSE(g.labels[0].visible);
  EXPECT_TRUE(g.labels[1].visible);
  EXPECT_FALSE(g.labels[2].visible);
  // From 300 cells up the wall no longer hides the ground behind it (the ray to (100, 60) passes
  // the wall's far side, y = 104, at z = 300 (1 - 76 / 120) = 110 > 60; to (60, 40) at 138).
  c.z = 300;
  c.pitch_deg = -65;
  out = render_with_depth(*t, c, scene, "balanced");
  g = ov::layout(*t, c, scene, out.depth, spec);
  // (The label in front is below this view: pitch is a vertical shear, docs/camera.md.)
  ASSERT_TRUE(g.labels[0].in_view && g.labels[2].in_view);
  for (int k : {0, 2})
    EXPECT_TRUE(g.labels[k].visible) << g.labels[k].text << " at " << g.labels[k].column << ", " << g.labels[k].row
                                     << " depth " << g.labels[k].depth << "; the buffer there: "
                                     << out.depth.at(int(g.labels[k].column), int(g.labels[k].row));
}

TEST(OverlayScaleBar, ItsLengthIsTheAnalyticOneAtTheCentreDepth) {
  const auto t = voxel::test::flat_terrain(512, 512, 0, true);
  Camera c;
  c.x = 256;
  c.y = 256;
  c.z = 100;
  c.pitch_deg = -30;
  c.fov_deg = 60;
  c.width = 400;
  c.height = 300;
  c.distance = 2000;
  const Scene scene;
  auto out = render_with_depth(*t, c, scene, "reference");
  ov::Spec spec;
  spec.scale_bar = true;
  const ov::Geometry g = ov::apply(out.image, *t, c, scene, out.depth, spec);
  ASSERT_TRUE(g.scale_bar);
  // The centre pixel's ray (row 150.5) meets z = 0 at depth d = z_cam / -slope; one pixel spans
  // d / F cells there (cells are 1 m); the bar is the largest 1/2/5 x 10^k m within W/4.
  const double F = 200 / std::tan(30 * M_PI / 180);
  const double horizon = 150 + F * std::tan(-30 * M_PI / 180);
  const double d = 100 / -((horizon - 150.5) / F);
  const double mpp = d / F;
  double metres = 0;
  for (double p = 1e-3; p < 1e9; p *= 10)
    for (double m : {1.0, 2.0, 5.0})
      if (m * p <= mpp * c.width / 4 * (1 + 1e-9)) metres = m * p;
  EXPECT_DOUBLE_EQ(g.scale_bar->metres, metres);
  EXPECT_NEAR(g.scale_bar->pixels, metres / mpp, 1.0);
  // Drawn: the bar's middle row is white for its length in whole pixels from one unit in.
  const int unit = std::max(9, c.height / 32), y = c.height - unit - 2;
  int run = 0;
  while (unit + run < c.width && white(out.image, unit + run, y)) ++run;
  EXPECT_NEAR(run, metres / mpp, 1.0);
}

TEST(OverlayScaleBar, ASkyCentreOmitsItWithAWarning) {
  const auto t = voxel::test::flat_terrain(64, 64, 0, true);
  Camera c;
  c.z = 10;
  c.pitch_deg = 30;
  auto out = render_with_depth(*t, c, Scene{}, "fast");
  ov::Spec spec;
  spec.scale_bar = true;
  const ov::Geometry g = ov::layout(*t, c, Scene{}, out.depth, spec);
  EXPECT_FALSE(g.scale_bar);
  ASSERT_EQ(g.warnings.size(), 1u);
}

TEST(OverlayRoundLength, OneTwoFiveTimesAPowerOfTen) {
  EXPECT_DOUBLE_EQ(ov::round_length(1), 1);
  EXPECT_DOUBLE_EQ(ov::round_length(1.99), 1);
  EXPECT_DOUBLE_EQ(ov::round_length(4.9), 2);
  EXPECT_DOUBLE_EQ(ov::round_length(999), 500);
  EXPECT_DOUBLE_EQ(ov::round_length(1000), 1000);
  EXPECT_DOUBLE_EQ(ov::round_length(0.07), 0.05);
}

TEST(OverlayFont, AMissingFontIsAnErrorNamingTheFile) {
  voxel::Image im(8, 8);
  ov::Spec spec;
  spec.title = "x";
  spec.font = "/nonexistent/Font.ttf";
  try {
    ov::draw(im, ov::Geometry{}, spec);
    FAIL() << "no error";
  } catch (const voxel::Error& e) {
    EXPECT_EQ(e.subject(), "/nonexistent/Font.ttf");
  }
}

}  // namespace
