// The sweep's eight-column AVX2 loop (renderer/src/sweep_avx2.hpp) draws the same bytes as the
// scalar loop: views of every sweep preset (`fast`: nearest reads, flat spans; `balanced` and
// `high`: bilinear reads, blended spans; all in fixed point) with and without it, on
// every layout it reads (a periodic map in one array, a bounded one, periodic and bounded terrains
// in tiles over several levels), widths that leave a tail of columns for the scalar loop, with
// depth and fog. Skipped on a CPU without AVX2 (only the scalar loop runs there).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include "test_terrain.hpp"
#include "voxel/render/render.hpp"
#include "voxel/render/sweep_simd.hpp"

using namespace voxel;
using namespace voxel::test;

namespace {

// Hills with texture: a height and a colour per level-0 sample (i, j).
std::uint16_t hill_code(std::int64_t i, std::int64_t j, int side) {
  const double k = 2 * std::numbers::pi / side;
  const double z = 40 + 25 * std::sin(3 * k * i) * std::cos(2 * k * j) + 10 * std::sin(7 * k * (i + j));
  return std::uint16_t(std::lround(z * 256));
}
Rgb hill_color(std::int64_t i, std::int64_t j) {
  return {std::uint8_t(i * 13 % 256), std::uint8_t(j * 7 % 256), std::uint8_t((i + j) * 3 % 256)};
}

// The hills in tiles of 64 over several levels (level k samples the hills at (i 2^k, j 2^k)).
class TiledHills final : public Terrain {
 public:
  TiledHills(int w, int h, bool periodic) {
    info_.name = "tiled-hills";
    info_.width = w;
    info_.height = h;
    info_.tile_size = 64;
    info_.levels = 4;
    info_.periodic = periodic;
    info_.scale = 1.0 / 256;
    info_.min_m = 0;
    info_.max_m = 80;
  }
  const TerrainInfo& info() const override { return info_; }
  std::shared_ptr<const Tile> tile(int level, int tx, int ty) const override {
    auto t = std::make_shared<Tile>();
    t->w = std::min(64, info_.level_width(level) - tx * 64);
    t->h = std::min(64, info_.level_height(level) - ty * 64);
    for (int r = 0; r < t->h; ++r)
      for (int c = 0; c < t->w; ++c) {
        const std::int64_t i = std::int64_t(tx * 64 + c) << level, j = std::int64_t(ty * 64 + r) << level;
        t->code.push_back(hill_code(i, j, info_.width));
        t->color.push_back(hill_color(i, j));
      }
    return t;
  }

 private:
  TerrainInfo info_;
};

std::shared_ptr<Terrain> hills_in_one_array(int w, int h, bool periodic) {
  std::vector<std::uint16_t> codes;
  std::vector<Rgb> colors;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      codes.push_back(hill_code(i, j, w));
      colors.push_back(hill_color(i, j));
    }
  return make_memory_terrain(w, h, std::move(codes), std::move(colors), 1.0 / 256, 0.0, periodic, "hills");
}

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
  const auto periodic_array = hills_in_one_array(256, 256, true);
  const auto bounded_array = hills_in_one_array(300, 220, false);
  const TiledHills periodic_tiles(512, 512, true), bounded_tiles(600, 450, false);
  const std::vector<const Terrain*> terrains{periodic_array.get(), bounded_array.get(), &periodic_tiles,
                                             &bounded_tiles};
  std::mt19937 rng(20261217);
  std::uniform_real_distribution<double> unit(0, 1);
  int compared = 0;
  for (const Terrain* terrain : terrains) {
    const TerrainInfo& info = terrain->info();
    for (int view = 0; view < 6; ++view) {
      Camera cam;
      cam.x = info.width * unit(rng);
      cam.y = info.height * unit(rng);
      cam.z = 80 + 120 * unit(rng);
      cam.heading_deg = 360 * unit(rng);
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
  Camera cam;
  cam.x = 100;
  cam.y = 100;
  cam.z = 90;
  cam.pitch_deg = -80;
  cam.width = 203;
  cam.height = 151;
  cam.distance = 600;
  for (const char* preset : {"fast", "balanced", "high"}) {
    const Frames f = both_loops(tiles, cam, Scene{}, preset);
    EXPECT_TRUE(f.simd.image.rgb == f.scalar.image.rgb) << preset;
    EXPECT_TRUE(f.simd.depth.depth == f.scalar.depth.depth) << preset;
  }
  EXPECT_TRUE(sweep_simd());  // both_loops() turned it back on
}

}  // namespace
