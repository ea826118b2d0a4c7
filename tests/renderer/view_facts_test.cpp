// Issue 26, renders that show nothing: RenderStats says which sample columns drew terrain and
// whether the camera is below the surface under it, from the render's own sweep or march, in every
// preset and in `reference`; view_warnings() words them. Checked against the image itself (a flat
// sky colour no terrain pixel has), also from outside the map where the map's edge rule
// (map_edge.hpp) starts a column's y-buffer at the base.
#include <gtest/gtest.h>

#include <string>

#include "image_metrics.hpp"
#include "test_terrain.hpp"
#include "voxel/render/render.hpp"

using namespace voxel;
using namespace voxel::test;

namespace {

const char* const kPresets[] = {"fast", "balanced", "high", "reference"};
constexpr int kSide = 256;

// The output columns of an image with a pixel that is not the flat sky.
int columns_with_terrain(const Image& img) {
  int n = 0;
  for (int c = 0; c < img.width; ++c)
    for (int r = 0; r < img.height; ++r)
      if (!same_color(img.pixel(c, r), kSky, 0)) {
        ++n;
        break;
      }
  return n;
}

Scene flat_sky() {
  Scene s;
  s.sky_flat = kSky;
  return s;
}

// The stats agree with the image: sample column for output column with one sample per pixel;
// with n x n samples an output column shows terrain where at least one of its n sample columns does.
void expect_counts_match_image(const RenderOutput& out, const Quality& q, const std::string& what) {
  const int shown = columns_with_terrain(out.image);
  const std::uint64_t n = std::uint64_t(q.supersample);
  if (n == 1) {
    EXPECT_EQ(out.stats.terrain_columns, std::uint64_t(shown)) << what;
  } else {
    EXPECT_GE(out.stats.terrain_columns, std::uint64_t(shown)) << what;
    EXPECT_LE(out.stats.terrain_columns, n * std::uint64_t(shown)) << what;
  }
}

// Over the middle of the bounded map looking down: every column's lower rows meet the ground
// within 60 cells of the camera, on the map (its top rows may look past the edge).
Camera over_the_map() {
  return Camera{.x = 128,
                .y = 128,
                .z = 100,
                .heading_deg = 30,
                .pitch_deg = -40,
                .fov_deg = 60,
                .width = 96,
                .height = 60,
                .distance = 300};
}

// West of the bounded map, looking east at its west wall 150 cells away.
Camera west_of_the_map(double z, double pitch) {
  return Camera{.x = -150,
                .y = 128,
                .z = z,
                .heading_deg = 90,
                .pitch_deg = pitch,
                .fov_deg = 60,
                .width = 96,
                .height = 60,
                .distance = 1000};
}

}  // namespace

TEST(ViewFacts, ANormalViewShowsTerrainInEveryColumnAndWarnsNothing) {
  auto t = hills_terrain(kSide, false);
  for (const std::string name : kPresets) {
    const Quality q = quality_preset(name);
    const RenderOutput out = render(*t, over_the_map(), flat_sky(), q);
    EXPECT_EQ(out.stats.terrain_columns, std::uint64_t(over_the_map().width) * q.supersample) << name;
    EXPECT_FALSE(out.stats.camera_below_terrain) << name;
    EXPECT_TRUE(view_warnings(out.stats).empty()) << name;
    expect_counts_match_image(out, q, name);
  }
}

// 5 m under the ground at the camera's own position, then 5 m over it (the presets read the
// ground nearest or bilinear at level 0: within 2.5 m of the exact surface on these slopes, at
// most 3.5 m a cell).
TEST(ViewFacts, ACameraUnderTheGroundSaysSo) {
  for (const bool periodic : {true, false}) {
    auto t = hills_terrain(kSide, periodic);
    Camera c = over_the_map();
    c.z = terrain_height_cells(*t, c.x, c.y) - 5;
    for (const std::string name : kPresets) {
      const RenderOutput out = render(*t, c, flat_sky(), quality_preset(name));
      EXPECT_TRUE(out.stats.camera_below_terrain) << name << " periodic " << periodic;
      EXPECT_EQ(view_warnings(out.stats), std::vector<std::string>{"camera below the terrain"}) << name;
    }
    c.z += 10;
    for (const std::string name : kPresets)
      EXPECT_FALSE(render(*t, c, flat_sky(), quality_preset(name)).stats.camera_below_terrain) << name;
  }
}

// Under the water surface counts as under the terrain: the view is the water's underside.
TEST(ViewFacts, ACameraUnderTheSeaIsBelowTheSurface) {
  auto t = hills_terrain(kSide, false);
  Scene scene = flat_sky();
  scene.sea_level = 80;  // above every hill (5-75 m)
  Camera c = over_the_map();
  c.z = 78;
  for (const std::string name : kPresets)
    EXPECT_TRUE(render(*t, c, scene, quality_preset(name)).stats.camera_below_terrain) << name;
}

TEST(ViewFacts, AViewAwayFromTheMapHasNoTerrain) {
  auto t = hills_terrain(kSide, false);
  Camera c = west_of_the_map(60, -10);
  c.heading_deg = 270;  // away from the map
  for (const std::string name : kPresets) {
    const RenderOutput out = render(*t, c, flat_sky(), quality_preset(name));
    EXPECT_EQ(out.stats.terrain_columns, 0u) << name;
    EXPECT_FALSE(out.stats.camera_below_terrain) << name;
    EXPECT_EQ(view_warnings(out.stats), std::vector<std::string>{"no terrain in view"}) << name;
    EXPECT_EQ(columns_with_terrain(out.image), 0) << name;
  }
}

// From outside, above the hills, looking down at the wall (pitch -10, as a flyover coming in):
// every column enters the map beyond d_near with its y-buffer at the base, and shows the wall.
TEST(ViewFacts, AViewOfTheMapFromOutsideShowsTerrain) {
  auto t = hills_terrain(kSide, false);
  const Camera c = west_of_the_map(120, -10);
  for (const std::string name : kPresets) {
    const Quality q = quality_preset(name);
    const RenderOutput out = render(*t, c, flat_sky(), q);
    EXPECT_EQ(out.stats.terrain_columns, std::uint64_t(c.width) * q.supersample) << name;
    EXPECT_TRUE(view_warnings(out.stats).empty()) << name;
    expect_counts_match_image(out, q, name);
  }
}

// From outside and below the map's base (its lowest height, about 15 m here: 40 - 25 - 10 at
// best over the samples): looking up, the walls above the base are in view; looking down, only rows
// below the base are, which show no terrain.
TEST(ViewFacts, FromBelowTheBaseOutsideTheMap) {
  auto t = hills_terrain(kSide, false);
  const double base = t->info().min_m;
  ASSERT_GT(base, 4.0);
  const Camera up = west_of_the_map(base - 4, 10), down = west_of_the_map(base - 4, -40);
  for (const std::string name : kPresets) {
    const Quality q = quality_preset(name);
    const RenderOutput a = render(*t, up, flat_sky(), q);
    EXPECT_GT(a.stats.terrain_columns, 0u) << name;
    EXPECT_TRUE(view_warnings(a.stats).empty()) << name;
    expect_counts_match_image(a, q, name + " up");
    const RenderOutput b = render(*t, down, flat_sky(), q);
    EXPECT_EQ(b.stats.terrain_columns, 0u) << name;
    EXPECT_EQ(view_warnings(b.stats), std::vector<std::string>{"no terrain in view"}) << name;
    EXPECT_EQ(columns_with_terrain(b.image), 0) << name;
  }
}

// With water shown the sea goes on beyond a bounded map's edge: facing away from the map, the
// view shows the sea, which counts as something in view.
TEST(ViewFacts, TheSeaBeyondTheEdgeIsInView) {
  auto t = hills_terrain(kSide, false);
  Scene scene = flat_sky();
  scene.sea_level = 20;
  Camera c = west_of_the_map(60, -10);
  c.heading_deg = 270;
  for (const std::string name : kPresets) {
    const Quality q = quality_preset(name);
    const RenderOutput out = render(*t, c, scene, q);
    EXPECT_EQ(out.stats.terrain_columns, std::uint64_t(c.width) * q.supersample) << name;
    EXPECT_TRUE(view_warnings(out.stats).empty()) << name;
    expect_counts_match_image(out, q, name);
  }
}
