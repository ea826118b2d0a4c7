// Issue 26, the map's own edge: seen from outside, a non-periodic map is a solid block whose side
// walls go down to the dataset's base (its lowest height, or the sea level with water) and below
// which there is no terrain, in every preset and in `reference` (docs/camera.md, "The map's own
// edge"); a camera over the map sees what it saw before.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "image_metrics.hpp"
#include "ray_oracle.hpp"
#include "test_terrain.hpp"
#include "voxel/render/map_pair.hpp"
#include "voxel/render/render.hpp"
#include "voxel/render/sweep_culling.hpp"
#include "voxel/render/sweep_simd.hpp"

using namespace voxel;
using namespace voxel::test;

namespace {

const char* const kPresets[] = {"fast", "balanced", "high", "reference"};
constexpr int kSide = 256;

// The rolling hills (5-75 m, cell 1 m), periodic or bounded.
std::shared_ptr<Terrain> hills(bool periodic) { return hills_terrain(kSide, periodic); }

// West of the map, looking east at its west wall x = 0 from 150 cells away: every column's ground
// line enters the map at depth 150 (f = (1, 0), so the edge is at d = 150 whatever u).
constexpr double kWallDepth = 150;
Camera outside_camera() {
  return Camera{.x = -kWallDepth,
                .y = 128,
                .z = 60,
                .heading_deg = 90,
                .pitch_deg = -10,
                .fov_deg = 60,
                .width = 160,
                .height = 100,
                .distance = 1000};
}

bool is_sky(const Image& img, int c, int r) { return same_color(img.pixel(c, r), kSky, 0); }

// Every column of a view of the west wall: the wall stands down to the base's row (the row of the
// base at the wall's depth) within one row, and no row below that is terrain (sky, or `water`).
void expect_block(const Terrain& t, const Scene& scene, double base_m, const std::string& what) {
  const Camera c = outside_camera();
  const View v(c);
  const double base_row = v.row_of(base_m, c.z, kWallDepth);  // where the base meets the wall
  ASSERT_GT(base_row, 5);
  ASSERT_LT(base_row, c.height - 5);
  for (const std::string name : kPresets) {
    const Image img = render(t, c, scene, quality_preset(name)).image;
    for (int col = 0; col < c.width; ++col) {
      int lowest = -1;  // the lowest terrain row
      for (int r = 0; r < c.height; ++r)
        if (!is_sky(img, col, r) && !(scene.sea_level && same_color(img.pixel(col, r), scene.water, 2))) lowest = r;
      ASSERT_GE(lowest, 0) << what << " " << name << " col " << col << ": no wall";
      // Pixel row r shows the wall while its centre r + 0.5 is above the base's row.
      EXPECT_NEAR(lowest + 0.5, base_row, 1.0) << what << " " << name << " col " << col;
      // The wall is a vertical face: no sky in the few rows above its foot.
      for (int r = lowest - 4; r <= lowest; ++r)
        EXPECT_FALSE(is_sky(img, col, r)) << what << " " << name << " col " << col << " row " << r;
    }
  }
}

}  // namespace

TEST(MapEdge, SeenFromOutsideTheWallsStopAtTheLowestHeight) {
  auto t = hills(false);
  Scene scene{.sky_flat = kSky};
  expect_block(*t, scene, t->info().min_m, "no water");
}

TEST(MapEdge, WithWaterTheWallsStopAtTheSeaLevel) {
  auto t = hills(false);
  Scene scene{.sky_flat = kSky};
  scene.sea_level = 20;  // above the lowest height (about 5 m)
  ASSERT_LT(t->info().min_m, 19);
  expect_block(*t, scene, 20, "sea 20 m");
}

// A camera over the map: the bottom rows are the ground under it, as before (no column is cut at
// the base), and a view that does not reach the edge is the periodic map's, byte for byte.
TEST(MapEdge, AViewFromOverTheMapIsUnchanged) {
  auto bounded = hills(false), periodic = hills(true);
  Scene scene{.sky_flat = kSky};
  // 90 cells deep at most (fov 60: 104 cells to the image's edges) from the centre: inside the map.
  const Camera c{.x = 128,
                 .y = 128,
                 .z = 80,
                 .heading_deg = 30,
                 .pitch_deg = -30,
                 .fov_deg = 60,
                 .width = 120,
                 .height = 80,
                 .distance = 90};
  for (const std::string name : kPresets) {
    const Image a = render(*bounded, c, scene, quality_preset(name)).image;
    const Image b = render(*periodic, c, scene, quality_preset(name)).image;
    EXPECT_TRUE(a.rgb == b.rgb) << name;
    for (int col = 0; col < c.width; ++col) EXPECT_FALSE(is_sky(a, col, c.height - 1)) << name << " col " << col;
  }
}

// `reference` against the ray oracle (tests/support/ray_oracle.hpp, which shares no code with the
// renderer) on the outside view at 64 x 40: the same pixels are terrain and sky.
TEST(MapEdge, ReferenceAgreesWithTheRayOracleFromOutside) {
  auto t = hills(false);
  oracle::Field f;
  f.width = f.height = kSide;
  f.periodic = false;
  for (int j = 0; j < kSide; ++j)
    for (int i = 0; i < kSide; ++i) {
      f.z.push_back(std::lround(rolling_hill_m(i, j, kSide) * 256) / 256.0);
      f.rgb.push_back({0, 0, 0});
    }
  Camera c = outside_camera();
  c.width = 64;
  c.height = 40;
  const oracle::Cam oc{c.x, c.y, c.z, c.heading_deg, c.pitch_deg, c.fov_deg, c.width, c.height, c.near, c.distance};
  const auto hits = oracle::trace(f, oc);
  Scene scene{.sky_flat = kSky};
  Quality q = quality_preset("reference");
  q.supersample = 1;  // one ray per pixel centre, as the oracle traces
  const Image img = render(*t, c, scene, q).image;
  int differ = 0, oracle_sky = 0;
  for (int r = 0; r < c.height; ++r)
    for (int col = 0; col < c.width; ++col) {
      const bool sky = std::isinf(hits[std::size_t(r) * c.width + col].d);
      oracle_sky += sky;
      differ += sky != is_sky(img, col, r);
    }
  // The block's foot is in view: a band of sky below it.
  EXPECT_GT(oracle_sky, c.width * 5);
  EXPECT_LE(differ, 0) << "pixels where reference and the oracle disagree on sky";
}

// The wall's foot comes from the y-buffer the sweep starts with, so the eight-column loop (where
// the CPU has AVX2) and the scalar one, and the sweep with and without culling, give the same bytes
// from outside too (the water scene: the base is the sea level).
TEST(MapEdge, TheWideAndScalarLoopsAndCullingGiveTheSameBytesFromOutside) {
  auto t = hills(false);
  Scene scene;
  scene.sea_level = 20;
  const Camera c = outside_camera();
  for (const std::string name : {"fast", "balanced", "high"}) {
    const Image wide = render(*t, c, scene, quality_preset(name)).image;
    set_sweep_simd(false);
    const Image scalar = render(*t, c, scene, quality_preset(name)).image;
    set_sweep_simd(true);
    set_sweep_culling(false);
    const Image unculled = render(*t, c, scene, quality_preset(name)).image;
    set_sweep_culling(true);
    EXPECT_TRUE(wide.rgb == scalar.rgb) << name;
    EXPECT_TRUE(wide.rgb == unculled.rgb) << name;
  }
}

// With water shown the sea goes on beyond the edge (docs/camera.md): seen from outside, the rows
// below the base's row at the wall are the sea (the full water colour: its depth is unknown there),
// not sky, in every preset and in `reference`; without water they stay sky.
TEST(MapEdge, WithWaterTheSeaGoesOnBelowTheBase) {
  auto t = hills(false);
  Scene scene{.sky_flat = kSky};
  scene.sea_level = 20;
  const Camera c = outside_camera();
  const double base_row = View(c).row_of(20, c.z, kWallDepth);
  for (const std::string name : kPresets) {
    const Image img = render(*t, c, scene, quality_preset(name)).image;
    for (int col = 0; col < c.width; ++col)
      for (int r = int(base_row) + 2; r < c.height; ++r)
        ASSERT_TRUE(same_color(img.pixel(col, r), scene.water, 0)) << name << " col " << col << " row " << r;
  }
  scene.sea_level.reset();
  for (const std::string name : kPresets) {
    const Image img = render(*t, c, scene, quality_preset(name)).image;
    EXPECT_TRUE(is_sky(img, c.width / 2, c.height - 1)) << name;
  }
}

// From over the map near its east edge, looking east past it: the rays that clear the hills at
// the edge (75 m at most) go on down to the sea beyond it within the draw distance.
TEST(MapEdge, WithWaterTheSeaGoesOnBeyondTheFarEdge) {
  auto t = hills(false);
  Scene scene{.sky_flat = kSky};
  scene.sea_level = 20;
  const Camera c{.x = 200,
                 .y = 128,
                 .z = 120,
                 .heading_deg = 90,
                 .pitch_deg = -10,
                 .fov_deg = 60,
                 .width = 160,
                 .height = 100,
                 .distance = 1000};
  const View v(c);
  // The rays at the edge (d = 56) above 80 m (slope > -40 / 56) and down to the sea (20 m) by
  // d = 900 (slope < -100 / 900): rows r whose centre has those slopes, slope = (y_h - r - 0.5) / F.
  const double r_top = v.horizon + 100.0 / 900 * v.focal;
  const double r_bottom = std::min(v.horizon + 40.0 / 56 * v.focal, double(c.height));
  const double r_far = v.horizon + 100.0 / c.distance * v.focal;  // the sea at the draw distance
  ASSERT_LT(r_top + 10, r_bottom);
  for (const std::string name : kPresets) {
    const Image img = render(*t, c, scene, quality_preset(name)).image;
    int water_rows = 0;
    for (int r = int(r_top) + 1; r < int(r_bottom) - 1; ++r) {
      EXPECT_TRUE(same_color(img.pixel(c.width / 2, r), scene.water, 0)) << name << " row " << r;
      ++water_rows;
    }
    EXPECT_GT(water_rows, 3) << name;
    EXPECT_TRUE(is_sky(img, c.width / 2, int(r_far) - 1)) << name;  // beyond the draw distance: sky
  }
}
