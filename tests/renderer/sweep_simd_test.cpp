// The sweep's eight-column AVX2 loop (renderer/src/sweep_avx2.hpp) draws the same bytes as the
// scalar loop: views of every sweep preset (`fast`: nearest reads, flat spans; `balanced` and
// `high`: bilinear reads, blended spans; all in fixed point) with and without it, on
// every layout it reads (a periodic map in one array, a bounded one, periodic and bounded terrains
// in tiles over several levels), widths that leave a tail of columns for the scalar loop, with
// depth and fog. Skipped on a CPU without AVX2 (only the scalar loop runs there).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "test_terrain.hpp"
#include "tiled_hills.hpp"
#include "voxel/render/render.hpp"
#include "voxel/render/sweep_simd.hpp"

using namespace voxel;
using namespace voxel::test;

namespace {

struct Frames {
  RenderOutput simd, scalar;
};

Frames both_loops(const Terrain& terrain, const Camera& cam, const Scene& scene, const std::string& preset) {
  RenderOptions options;
  options.want_depth = true;
  const Quality quality = quality_preset(preset);
  Frames f;
  f.simd = render(terrain, cam, scene, quality, options);
  set_sweep_simd(false);
  f.scalar = render(terrain, cam, scene, quality, options);
  set_sweep_simd(true);
  return f;
}

class SweepSimd : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!__builtin_cpu_supports("avx2")) GTEST_SKIP() << "no AVX2 on this CPU: only the scalar loop runs";
  }
};

TEST_F(SweepSimd, DrawsTheScalarLoopsBytesOnEveryLayout) {
  const HillLayouts layouts(false);
  std::mt19937 rng(20261217);
  std::uniform_real_distribution<double> unit(0, 1);
  int compared = 0;
  for (const Terrain* terrain : layouts.all()) {
    const TerrainInfo& info = terrain->info();
    for (int view = 0; view < 6; ++view) {
      Camera cam{.x = info.width * unit(rng),
                 .y = info.height * unit(rng),
                 .z = 80 + 120 * unit(rng),
                 .heading_deg = 360 * unit(rng)};
      cam.pitch_deg = -45 + 40 * unit(rng);  // looking down: terrain in every frame
      cam.fov_deg = 40 + 100 * unit(rng);
      cam.width = 157 + 40 * view;  // columns not a multiple of 8: the scalar loop takes a tail
      cam.height = 97;
      cam.distance = 300 + 900 * unit(rng);
      Scene scene;
      if (view % 3 == 2) scene.fog_distance = 400;
      for (const char* preset : {"fast", "balanced", "high"}) {
        const Frames f = both_loops(*terrain, cam, scene, preset);
        SCOPED_TRACE(testing::Message() << info.name << (info.periodic ? " periodic" : " bounded") << " view " << view
                                        << " " << preset);
        ASSERT_EQ(f.simd.image.rgb.size(), f.scalar.image.rgb.size());
        EXPECT_TRUE(f.simd.image.rgb == f.scalar.image.rgb);
        EXPECT_TRUE(f.simd.depth.depth == f.scalar.depth.depth);
        // Terrain in the frame (a finite depth): a view of sky alone would compare nothing.
        EXPECT_TRUE(std::any_of(f.simd.depth.depth.begin(), f.simd.depth.depth.end(),
                                [](float d) { return std::isfinite(d); }));
        ++compared;
      }
    }
  }
  EXPECT_EQ(compared, 72);
}

TEST_F(SweepSimd, TheSwitchChangesOnlyTheLoopNotThePixels) {
  // A steep look down onto tiles, where columns fill up (the loop's full-column count) and spans
  // reach the top of the frame.
  const TiledHills tiles(512, 512, true);
  Camera cam{.x = 100, .y = 100, .z = 90, .pitch_deg = -80, .width = 203, .height = 151, .distance = 600};
  for (const char* preset : {"fast", "balanced", "high"}) {
    const Frames f = both_loops(tiles, cam, Scene{}, preset);
    EXPECT_TRUE(f.simd.image.rgb == f.scalar.image.rgb) << preset;
    EXPECT_TRUE(f.simd.depth.depth == f.scalar.depth.depth) << preset;
  }
  EXPECT_TRUE(sweep_simd());  // both_loops() turned it back on
}

}  // namespace
