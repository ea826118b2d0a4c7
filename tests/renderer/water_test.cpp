// Issue 10, render side: nodata is no terrain (neither drawn nor occluding) in every preset and in
// reference; water at a sea level is a flat surface in the water colour, darker with depth.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>

#include "../../renderer/src/water.hpp"
#include "image_metrics.hpp"
#include "nodata_terrain.hpp"
#include "test_terrain.hpp"
#include "voxel/core/error.hpp"
#include "voxel/render/render.hpp"

using namespace voxel;
using namespace voxel::test;

namespace {

const char* const kPresets[] = {"fast", "balanced", "high", "reference"};

constexpr std::uint16_t kHole = 200;  // tall where it is terrain: it hides the red wall

// Ground at 10 m and a band of code kHole over rows [110, 250) with, when `wall`, a red wall of
// 60 m over rows [100, 110) behind it, else the band reaching the far edge (row 0). nodata =
// kHole marks the band as nodata, nodata = -1 leaves it tall terrain.
std::shared_ptr<Terrain> holed_terrain(bool wall, int nodata, bool sea = false) {
  const int n = 512;
  std::vector<std::uint16_t> codes(std::size_t(n) * n, 10);
  std::vector<Rgb> colors(codes.size(), kGround);
  for (int j = 0; j < 250; ++j)
    for (int i = 0; i < n; ++i) {
      const bool is_wall = wall && j >= 100 && j < 110;
      if (wall && j < 100) continue;
      codes[std::size_t(j) * n + i] = is_wall ? 60 : kHole;
      colors[std::size_t(j) * n + i] = is_wall ? kWall : Rgb{255, 255, 255};
    }
  return std::make_shared<NodataTerrain>(n, n, std::move(codes), std::move(colors), nodata, sea);
}

Camera north_camera() { return Camera{.x = 256, .y = 400, .z = 30, .width = 101, .height = 300, .distance = 2000}; }

// The wall's face (red, blending into the ground's green along the bilinear ramp at its foot).
bool is_red(const std::uint8_t* p) { return p[0] > p[1] + 50 && p[0] > p[2] + 50; }

}  // namespace

// Through a nodata band that reaches the map's far edge, the sky shows; where the band is terrain
// (tall), it does not.
TEST(Nodata, ShowsTheSkyThroughAHoleInEveryPreset) {
  auto plain = holed_terrain(false, -1), holed = holed_terrain(false, kHole);
  Scene scene{.sky_flat = kSky};
  const Camera c = north_camera();
  View v(c);
  for (const std::string name : kPresets) {
    Quality q = quality_preset(name);
    Image a = render(*plain, c, scene, q).image, b = render(*holed, c, scene, q).image;
    int checked = 0;
    for (int r = 0; r < c.height; ++r) {
      const double s = v.slope_at(r + 0.5);
      if (s >= 0) continue;
      const double d = (10 - c.z) / s;      // where the ray meets the ground's height
      if (!(d > 160 && d < 390)) continue;  // over the hole, a few cells from its edges
      ++checked;
      EXPECT_TRUE(same_color(b.pixel(50, r), kSky, 2)) << name << " row " << r;
      EXPECT_FALSE(same_color(a.pixel(50, r), kSky, 2)) << name << " row " << r;
    }
    EXPECT_GT(checked, 2);
  }
}

// A nodata band in front of a red wall neither draws nor occludes: the wall shows, its top where
// the contract puts it (y = 109.5, as the analytic wall test has it); as terrain, it hides it.
TEST(Nodata, TerrainBehindAHoleIsVisibleInEveryPreset) {
  auto plain = holed_terrain(true, -1), holed = holed_terrain(true, kHole);
  Scene scene{.sky_flat = kSky};
  const Camera c = north_camera();
  View v(c);
  const int col = 50;
  for (const std::string name : kPresets) {
    Quality q = quality_preset(name);
    Image a = render(*plain, c, scene, q).image, b = render(*holed, c, scene, q).image;
    int red_plain = 0, first = -1;
    for (int r = 0; r < c.height; ++r) {
      red_plain += is_red(a.pixel(col, r));
      if (first < 0 && !same_color(b.pixel(col, r), kSky, 2)) first = r;
    }
    EXPECT_EQ(red_plain, 0) << name << ": the tall band hides the wall when it is terrain";
    ASSERT_GE(first, 0) << name;
    EXPECT_NEAR(first, v.row_of(60, c.z, 400 - 109.5), 1.5) << name;
    EXPECT_TRUE(is_red(b.pixel(col, first + 1))) << name;
    // Below the wall's top nothing is sky down to the near ground: the wall's face fills it.
    for (int r = first; r < c.height; ++r) EXPECT_FALSE(same_color(b.pixel(col, r), kSky, 2)) << name << " row " << r;
  }
}

TEST(Nodata, MarkedAsSeaIsWaterAtTheLowestHeightWithoutASeaLevel) {
  auto marked_ptr = holed_terrain(true, kHole, true);
  const Terrain& marked = *marked_ptr;
  Scene scene{.sky_flat = kSky};
  const Camera c = north_camera();
  View v(c);
  ASSERT_EQ(marked.info().min_m, 10);  // the ground's height: the water lies flush with it
  for (const std::string name : kPresets) {
    Image img = render(marked, c, scene, quality_preset(name)).image;
    int red = 0;
    for (int r = 0; r < c.height; ++r) {
      red += is_red(img.pixel(50, r));
      const double s = v.slope_at(r + 0.5);
      if (s >= 0) continue;
      const double d = (10 - c.z) / s;
      if (d > 160 && d < 240) {
        EXPECT_TRUE(same_color(img.pixel(50, r), scene.water, 2)) << name << " row " << r;
      }
    }
    EXPECT_GE(red, 2) << name;
  }
}

// Flat ground at 10 m under a sea at 25 m, seen from 30 m: the water's rows are those of flat
// ground at 25 m, in the water colour shaded for 15 m of depth.
TEST(Water, FlatSeaGivesTheAnalyticRowsAndTheDepthShade) {
  auto terrain = flat_terrain(1024, 1024, 10, true);
  Scene scene{.sky_flat = kSky};
  scene.sea_level = 25;
  Camera c;
  c.x = c.y = 512;
  c.z = 30;
  c.pitch_deg = -10;
  c.width = 64;
  c.height = 200;
  c.distance = 300;
  View v(c);
  const Rgb want = water_color(scene.water, 15);
  for (const std::string name : kPresets) {
    Image img = render(*terrain, c, scene, quality_preset(name)).image;
    int first = -1;
    for (int r = 0; r < c.height; ++r)
      if (!same_color(img.pixel(32, r), kSky, 2)) {
        first = r;
        break;
      }
    // The first water row: the smallest r whose ray meets z = 25 within the draw distance.
    int expected = c.height;
    for (int r = 0; r < c.height; ++r) {
      const double s = v.slope_at(r + 0.5);
      if (s < 0 && (25 - c.z) / s <= c.distance) {
        expected = r;
        break;
      }
    }
    EXPECT_NEAR(first, expected, 1) << name;
    EXPECT_TRUE(same_color(img.pixel(32, c.height - 1), want, 1)) << name;
    EXPECT_TRUE(same_color(img.pixel(32, (expected + c.height) / 2), want, 1)) << name;
  }
  scene.sea_level = NAN;
  EXPECT_THROW(render(*terrain, c, scene, quality_preset("fast")), Error);
}

// Hills half under water: the presets against reference, as docs/accuracy.md measures them
// without water. Bounds per preset at about 1.3x the measured MAE, measured with
//   build/tests/renderer/water_test --gtest_filter='*PresetsAreNear*'   (it prints MAE and PSNR):
// fast 5.42 (25.0 dB), balanced 2.18 (30.6 dB), high 1.08 (36.2 dB); fast stays at its earlier
// 6.0 (1.1x), which was already inside that.
TEST(Water, PresetsAreNearReferenceOnAWaterView) {
  auto terrain = hills_terrain();
  Scene scene;
  scene.sea_level = 40;
  Camera c{
      .x = 30, .y = 200, .z = 90, .heading_deg = 40, .pitch_deg = -15, .width = 160, .height = 100, .distance = 600};
  Image ref = render(*terrain, c, scene, quality_preset("reference")).image;
  const std::pair<std::string, double> max_mae[] = {{"fast", 6.0}, {"balanced", 2.8}, {"high", 1.4}};
  for (const auto& [name, bound] : max_mae) {
    Image img = render(*terrain, c, scene, quality_preset(name)).image;
    const double mae = mean_abs_error(img, ref);
    std::printf("water view: %s mean abs error %.2f, PSNR %.1f dB\n", name.c_str(), mae, psnr(img, ref));
    EXPECT_LE(mae, bound) << name;
  }
}
