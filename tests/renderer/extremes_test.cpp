// Numbers at the extremes (ctest label `extremes`): huge coordinates on periodic maps, headings
// that differ by whole turns, pitch and fov limits, a camera below the ground, tiny and huge draw
// distances, 1x1 and the largest allowed image, heights 0 and 65535. No NaN or Inf reaches a
// pixel, and results agree with the wrapped or analytic answer. Tolerances are stated per test.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include "image_metrics.hpp"
#include "test_terrain.hpp"
#include "voxel/core/error.hpp"
#include "voxel/render/render.hpp"

using namespace voxel;
using namespace voxel::test;

namespace {

Camera hills_camera() {
  return Camera{
      .x = 40.25, .y = 77.5, .z = 90, .heading_deg = 20, .pitch_deg = -8, .width = 96, .height = 64, .distance = 600};
}

RenderOptions with_depth() {
  RenderOptions o;
  o.want_depth = true;
  return o;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

// Tolerance: bit-identical. The position is reduced exactly (fmod) before anything else.
TEST(Extremes, HugePositionsOnAPeriodicMapRenderTheWrappedView) {
  auto terrain = hills_terrain(256);
  for (const std::string q : {"fast", "balanced", "reference"}) {
    Quality quality = quality_preset(q);
    if (quality.reference) quality.supersample = 1;
    for (double big : {1e6, 1e9, 1e12, 1e15}) {
      Camera near = hills_camera(), far = hills_camera();
      far.x = big;        // multiples of 256 plus the same fraction are not representable at 1e15,
      far.y = big + 0.5;  // so compare with the exactly wrapped value instead
      near.x = std::fmod(big, 256.0);
      near.y = std::fmod(big + 0.5, 256.0);
      Image a = render(*terrain, near, {}, quality).image, b = render(*terrain, far, {}, quality).image;
      EXPECT_EQ(a.rgb, b.rgb) << q << " at " << big;
    }
  }
}

TEST(Extremes, HeadingsThatDifferByWholeTurnsAreIdentical) {
  auto terrain = hills_terrain(256);
  Camera c = hills_camera();
  c.heading_deg = 0;
  Image a = render(*terrain, c, {}, quality_preset("balanced")).image;
  c.heading_deg = 360;
  Image b = render(*terrain, c, {}, quality_preset("balanced")).image;
  c.heading_deg = -720;
  Image d = render(*terrain, c, {}, quality_preset("balanced")).image;
  EXPECT_EQ(a.rgb, b.rgb);
  EXPECT_EQ(a.rgb, d.rgb);
}

// Pitch +-89: the horizon is far off the image; looking up shows only sky over flat ground,
// looking down only ground.
TEST(Extremes, PitchLimitsShowAllSkyOrAllGround) {
  auto terrain = flat_terrain(128, 128, 0, true);
  Scene scene{.sky_flat = kSky};
  Camera c{.z = 50, .width = 40, .height = 30, .distance = 1e4};
  for (const std::string q : {"fast", "high", "reference"}) {
    c.pitch_deg = 89;
    Image up = render(*terrain, c, scene, quality_preset(q)).image;
    c.pitch_deg = -89;
    Image down = render(*terrain, c, scene, quality_preset(q)).image;
    for (int r = 0; r < c.height; ++r)
      for (int col = 0; col < c.width; ++col) {
        ASSERT_TRUE(same_color(up.pixel(col, r), kSky)) << q;
        ASSERT_TRUE(same_color(down.pixel(col, r), kGround, 1)) << q;
      }
  }
}

// fov 1 and 179: the first ground row still follows the formula (within one row for sweeps).
TEST(Extremes, FovLimitsKeepTheHorizon) {
  auto terrain = flat_terrain(128, 128, 0, true);
  Scene scene{.sky_flat = kSky};
  for (double fov : {1.0, 179.0}) {
    Camera c{.z = 10, .pitch_deg = fov < 10 ? -0.3 : -10, .fov_deg = fov, .width = 64, .height = 48, .distance = 5000};
    View v(c);
    int expected = c.height;
    for (int r = 0; r < c.height; ++r) {
      double s = v.slope_at(r + 0.5);
      if (s < 0 && -c.z / s <= c.distance) {
        expected = r;
        break;
      }
    }
    for (const std::string q : {"fast", "balanced", "reference"}) {
      Image img = render(*terrain, c, scene, quality_preset(q)).image;
      int first = c.height;
      for (int r = 0; r < c.height; ++r)
        if (!same_color(img.pixel(c.width / 2, r), kSky, 2)) {
          first = r;
          break;
        }
      EXPECT_NEAR(first, expected, 1) << q << " fov " << fov;
    }
  }
}

TEST(Extremes, CameraBelowTheGroundSeesOnlyGround) {
  auto terrain = flat_terrain(128, 128, 100, true);
  Scene scene{.sky_flat = kSky};
  Camera c;
  c.z = 20;  // 80 cells under the surface
  c.width = 32;
  c.height = 24;
  for (const std::string q : {"fast", "balanced", "high", "reference"}) {
    Image img = render(*terrain, c, scene, quality_preset(q)).image;
    for (int r = 0; r < c.height; ++r)
      for (int col = 0; col < c.width; ++col) ASSERT_TRUE(same_color(img.pixel(col, r), kGround, 1)) << q;
  }
}

// Draw distance 1 (all but the nearest ground is cut) and 1e6 (bounded time: under 20 s for
// every quality at 64x48 on this 2-core machine; fast and balanced in well under a second).
TEST(Extremes, TinyAndHugeDrawDistancesStayBounded) {
  auto terrain = hills_terrain(256);
  for (double distance : {1.0, 1e6}) {
    for (const std::string q : {"fast", "balanced", "high", "reference"}) {
      Camera c = hills_camera();
      c.width = 64;
      c.height = 48;
      c.distance = distance;
      auto t0 = std::chrono::steady_clock::now();
      RenderOutput out = render(*terrain, c, {}, quality_preset(q), with_depth());
      EXPECT_LT(seconds_since(t0), 20.0) << q << " distance " << distance;
      for (float d : out.depth.depth) ASSERT_TRUE(std::isinf(d) || (d >= 0 && d <= distance * 1.0001)) << q;
    }
  }
}

TEST(Extremes, OnePixelAndTheLargestAllowedImage) {
  auto terrain = hills_terrain(256);
  Camera c = hills_camera();
  c.width = 1;
  c.height = 1;
  for (const std::string q : {"fast", "reference"})
    EXPECT_EQ(render(*terrain, c, {}, quality_preset(q)).image.rgb.size(), 3u);
  RenderOptions options;
  options.limits.max_pixels = 2048 * 2048;
  c.width = 2048;
  c.height = 2048;
  EXPECT_EQ(render(*terrain, c, {}, quality_preset("fast"), options).image.width, 2048);
  c.width = 2049;
  EXPECT_THROW(render(*terrain, c, {}, quality_preset("fast"), options), Error);
}

// 16-bit codes 0 and 65535 (scale 1: a 65535-cell wall) seen from altitude 0: no overflow, the
// wall fills the rows above the horizon that the formula predicts, and depths are finite.
TEST(Extremes, HeightsZeroAnd65535) {
  const int n = 64;
  std::vector<std::uint16_t> codes(n * n, 0);
  std::vector<Rgb> colors(n * n, kGround);
  for (int i = 0; i < n; ++i) codes[10 * n + i] = 65535, colors[10 * n + i] = kWall;
  auto terrain = make_memory_terrain(n, n, codes, colors, 1.0, 0.0, false, "extreme");
  Scene scene{.sky_flat = kSky};
  Camera c{.x = 32, .y = 60, .z = 0, .width = 32, .height = 32, .distance = 100};
  for (const std::string q : {"fast", "balanced", "reference"}) {
    RenderOutput out = render(*terrain, c, scene, quality_preset(q), with_depth());
    // A 65535-high wall 50 cells away covers every row above the horizon (pitch 0).
    for (int r = 0; r < 16; ++r) ASSERT_FALSE(same_color(out.image.pixel(16, r), kSky)) << q << " row " << r;
    for (float d : out.depth.depth) ASSERT_FALSE(std::isnan(d));
  }
}

TEST(Extremes, FarOutsideANonPeriodicMapIsAllSky) {
  auto terrain = flat_terrain(64, 64, 10, false);
  Scene scene{.sky_flat = kSky};
  Camera c{.x = 1e12, .y = -1e12, .z = 50, .width = 16, .height = 16};
  for (const std::string q : {"fast", "reference"}) {
    Image img = render(*terrain, c, scene, quality_preset(q)).image;
    for (int i = 0; i < 16 * 16; ++i) ASSERT_TRUE(same_color(img.rgb.data() + 3 * i, kSky)) << q;
  }
}

// Grazing along a flat plain at the horizon, depth near zero, 1e15 cells: finite depths only.
TEST(Extremes, GrazingViewsAndNearZeroDepthsGiveFiniteDepths) {
  auto terrain = flat_terrain(128, 128, 0, true);
  Camera c;
  c.x = 1e15;
  c.z = 1e-6;  // grazing: a millionth of a cell above the plain
  c.near = 1e-9;
  c.width = 48;
  c.height = 32;
  c.distance = 1e5;
  for (const std::string q : {"fast", "balanced", "reference"}) {
    RenderOutput out = render(*terrain, c, {}, quality_preset(q), with_depth());
    for (float d : out.depth.depth) ASSERT_TRUE(std::isinf(d) || (d > 0 && std::isfinite(d))) << q;
    // Below the horizon is ground for every quality.
    ASSERT_TRUE(std::isfinite(out.depth.at(24, 31))) << q;
  }
}

// Asking for depth must not change a single pixel of the image (the server's format=depth and
// `voxel render --depth-out` rely on it).
TEST(Extremes, DepthOutputNeverChangesTheImage) {
  auto terrain = hills_terrain(256);
  for (const std::string q : {"fast", "balanced", "high", "reference"}) {
    Camera c = hills_camera();
    Image plain = render(*terrain, c, {}, quality_preset(q)).image;
    Image with = render(*terrain, c, {}, quality_preset(q), with_depth()).image;
    EXPECT_EQ(plain.rgb, with.rgb) << q;
  }
}
