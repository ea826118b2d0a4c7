// The sweep's skipping of depth steps that cannot draw (renderer/src/sweep.cpp, line_hidden: the
// highest code under a step's ground line, from the tiles' 16 x 16 block maxima, projects below
// every empty row of the strip) leaves the image as it was: views of the flat-span presets over
// every layout it bounds (a periodic map in one array, a bounded one, periodic and bounded terrains
// in tiles over several levels, with water and nodata) with and without it, byte for byte, depth
// included, for flat spans (`fast`, the classic loop) and blended ones (`balanced`, `high`: the
// last skipped step is run before the next drawn one, for the columns' previous samples); and
// where it can bound nothing (tiles off the 16-sample grid) it skips nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "test_terrain.hpp"
#include "tiled_hills.hpp"
#include "voxel/render/render.hpp"
#include "voxel/render/sweep_culling.hpp"

using namespace voxel;
using namespace voxel::test;

namespace {

struct Frames {
  RenderOutput culled, full;
};

Frames with_and_without(const Terrain& terrain, const Camera& cam, const Scene& scene, const Quality& quality) {
  RenderOptions options;
  options.want_depth = true;
  Frames f;
  f.culled = render(terrain, cam, scene, quality, options);
  set_sweep_culling(false);
  f.full = render(terrain, cam, scene, quality, options);
  set_sweep_culling(true);
  return f;
}

// The classic loop's knobs (bench/bench_trade.cpp): nearest, flat spans, level 0, step 1 + 0.005 k.
Quality classic() {
  Quality q = quality_preset("fast");
  q.step_growth = 0;
  q.step_increment = 0.005;
  q.lod_bias = -1e9;
  return q;
}

}  // namespace

TEST(SweepCulling, SkipsStepsAndKeepsEveryByteOnEveryLayout) {
  const HillLayouts layouts(true);
  std::mt19937 rng(20261217);
  std::uniform_real_distribution<double> unit(0, 1);
  int compared = 0;
  for (const Terrain* terrain : layouts.all()) {
    const TerrainInfo& info = terrain->info();
    std::uint64_t culled = 0;
    for (int view = 0; view < 8; ++view) {
      Camera cam{.x = info.width * unit(rng),
                 .y = info.height * unit(rng),
                 .z = 30 + 150 * unit(rng),
                 .heading_deg = 360 * unit(rng),
                 .pitch_deg = -40 + 45 * unit(rng),
                 .fov_deg = 40 + 100 * unit(rng),
                 .width = 157 + 40 * view,
                 .height = 97,
                 .distance = 300 + 1500 * unit(rng)};
      Scene scene;
      if (view % 4 == 1) scene.fog_distance = 400;
      if (view % 4 == 2) scene.sea_level = 45;  // water: codes below it lifted to the surface
      for (const Quality& quality :
           {quality_preset("fast"), classic(), quality_preset("balanced"), quality_preset("high")}) {
        const Frames f = with_and_without(*terrain, cam, scene, quality);
        SCOPED_TRACE(testing::Message() << info.name << (info.periodic ? " periodic" : " bounded") << " view " << view
                                        << " " << (quality.step_increment > 0 ? "classic" : quality.name));
        ASSERT_EQ(f.culled.image.rgb.size(), f.full.image.rgb.size());
        EXPECT_TRUE(f.culled.image.rgb == f.full.image.rgb);
        EXPECT_TRUE(f.culled.depth.depth == f.full.depth.depth);
        EXPECT_EQ(f.full.stats.culled_steps, 0u);
        EXPECT_EQ(f.culled.stats.depth_steps, f.full.stats.depth_steps);
        culled += f.culled.stats.culled_steps;
        ++compared;
      }
    }
    // The views skip steps on every layout (else the comparison above would test nothing).
    EXPECT_GT(culled, 0u) << info.name << (info.periodic ? " periodic" : " bounded");
  }
  EXPECT_EQ(compared, 128);
}

TEST(SweepCulling, TilesOffTheBlockGridSkipNothing) {
  // Tiles of 40 samples: block maxima on a 16-sample grid cannot be looked up across them.
  const TiledHills off_grid(400, 400, true, 40, false);
  const TiledHills on_grid(512, 512, true, 64, false);
  Camera cam{.x = 100, .y = 100, .z = 120, .pitch_deg = -10, .width = 200, .height = 120, .distance = 1200};
  for (const char* preset : {"fast", "balanced"}) {
    const Frames off = with_and_without(off_grid, cam, Scene{}, quality_preset(preset));
    EXPECT_EQ(off.culled.stats.culled_steps, 0u) << preset;
    EXPECT_TRUE(off.culled.image.rgb == off.full.image.rgb) << preset;
    // The same view on the grid does skip.
    const Frames on = with_and_without(on_grid, cam, Scene{}, quality_preset(preset));
    EXPECT_GT(on.culled.stats.culled_steps, 0u) << preset;
    EXPECT_TRUE(on.culled.image.rgb == on.full.image.rgb) << preset;
  }
  EXPECT_TRUE(sweep_culling());  // with_and_without() turned it back on
}
