// The sweep's screen-space tolerance (Quality::tolerance, `tolerance=PX`; docs/camera.md): the
// step choice skips the schedule's depth steps over which the blocks' height range (max - min),
// projected at the step's depth, stays within the tolerance. A tiny tolerance is the preset's
// sweep; flat ground at a large one takes far fewer steps than rough ground (steps counted, not
// timed); on a real map the error against `reference` grows with the tolerance; the extremes
// render without overflow; the block minima bound every code under them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <vector>

#include "image_metrics.hpp"
#include "test_terrain.hpp"
#include "tiled_hills.hpp"
#include "voxel/core/error.hpp"
#include "voxel/render/render.hpp"
#include "voxel/render/texel.hpp"

using namespace voxel;
using namespace voxel::test;

namespace {

Quality with_tolerance(const char* preset, double px) {
  Quality q = quality_preset(preset);
  q.tolerance = px;
  return q;
}

Camera hills_camera() {
  return Camera{
      .x = 100, .y = 180, .z = 110, .heading_deg = 30, .pitch_deg = -15, .width = 320, .height = 200, .distance = 900};
}

}  // namespace

// Block minima and maxima bound every code of their block (nodata's kNoTerrainCode included).
TEST(ToleranceBlocks, MinimaAndMaximaBoundEveryCodeOfTheirBlock) {
  Tile tile;
  tile.w = 37;  // edge blocks narrower than 16
  tile.h = 21;
  tile.code.resize(std::size_t(tile.w) * tile.h);
  tile.color.resize(tile.code.size());
  for (std::size_t k = 0; k < tile.code.size(); ++k) tile.code[k] = std::uint16_t((k * 7919) % 5000);
  TexelMap map;
  map.nodata = int(tile.code[5]);
  const PackedTile p = pack_tile(tile, map);
  const int bw = (tile.w + kCodeBlock - 1) / kCodeBlock;
  ASSERT_EQ(p.code_min.size(), p.code_max.size());
  for (int j = 0; j < tile.h; ++j)
    for (int i = 0; i < tile.w; ++i) {
      const std::size_t b = std::size_t(j / kCodeBlock) * bw + i / kCodeBlock;
      const float c = p.texel[std::size_t(j) * tile.w + i].code;
      EXPECT_LE(p.code_min[b], c);
      EXPECT_GE(p.code_max[b], c);
    }
  EXPECT_EQ(p.code_min[0], kNoTerrainCode);  // the nodata sample is in block 0
}

// A tolerance far below a pixel skips only where the blocks are flat to the last code or the
// ground cannot reach an empty row (as culling): on rolling hills (no two neighbouring codes
// alike) it is the preset's image, byte for byte, on every layout the hills come in (one array,
// tiles over several levels, bounded, periodic), in no more steps.
TEST(ToleranceSweep, ATinyToleranceIsThePresetsSweep) {
  const HillLayouts layouts(true);
  for (const Terrain* terrain : layouts.all()) {
    for (const char* preset : {"fast", "balanced", "high"}) {
      SCOPED_TRACE(terrain->info().name + " " + preset);
      const RenderOutput exact = render(*terrain, hills_camera(), {}, quality_preset(preset));
      const RenderOutput tiny = render(*terrain, hills_camera(), {}, with_tolerance(preset, 1e-6));
      EXPECT_TRUE(tiny.image.rgb == exact.image.rgb);
      EXPECT_LE(tiny.stats.depth_steps, exact.stats.depth_steps);
    }
  }
}

// Flat ground has no height range: at a large tolerance its strips skip up to the step limit;
// rough ground (the hills) keeps most of its steps. Counted in depth steps swept.
TEST(ToleranceSweep, FlatGroundTakesFarFewerStepsThanRoughGround) {
  const auto flat = flat_terrain(256, 256, 40, true);
  const auto hills = hills_terrain(256, true);
  const Quality q = with_tolerance("fast", 2);
  const std::uint64_t flat_steps = render(*flat, hills_camera(), {}, q).stats.depth_steps;
  const std::uint64_t flat_all = render(*flat, hills_camera(), {}, quality_preset("fast")).stats.depth_steps;
  const std::uint64_t hill_steps = render(*hills, hills_camera(), {}, q).stats.depth_steps;
  const std::uint64_t hill_all = render(*hills, hills_camera(), {}, quality_preset("fast")).stats.depth_steps;
  std::cout << "  depth steps at tolerance 2 px: flat " << flat_steps << " of " << flat_all << ", hills " << hill_steps
            << " of " << hill_all << "\n";
  EXPECT_LT(flat_steps * 10, flat_all);      // measured: see the line above
  EXPECT_GT(hill_steps * 10, hill_all * 3);  // rough near ground keeps its short steps
  EXPECT_LT(flat_steps * 10, hill_steps);
}

// On a real map the error against `reference` grows with the tolerance (each step at most a
// little below the one before: the skips change which samples draw), and the work falls.
TEST(ToleranceSweep, ErrorGrowsAndWorkFallsWithTheToleranceOnC1W) {
  VOXEL_REQUIRE_COMANCHE("C1W.png", "D1.png");
  auto terrain = comanche("C1W.png", "D1.png");
  const Camera cam{
      .x = 512, .y = 800, .z = 150, .heading_deg = 20, .pitch_deg = -25, .width = 320, .height = 200, .distance = 800};
  const Image ref = render(*terrain, cam, {}, quality_preset("reference")).image;
  const RenderOutput base = render(*terrain, cam, {}, quality_preset("fast"));
  double last_mae = mean_abs_error(base.image, ref);
  std::uint64_t last_steps = base.stats.depth_steps;
  const double first_mae = last_mae;
  std::cout << "  fast: MAE " << last_mae << ", " << last_steps << " steps\n";
  for (double px : {0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 64.0}) {
    const RenderOutput out = render(*terrain, cam, {}, with_tolerance("fast", px));
    const double mae = mean_abs_error(out.image, ref);
    std::cout << "  tolerance " << px << ": MAE " << mae << ", PSNR " << psnr(out.image, ref) << " dB, "
              << out.stats.depth_steps << " steps\n";
    EXPECT_GE(mae, last_mae - 0.05) << px;  // monotonic within 0.05 (measured dips below 0.02)
    EXPECT_LE(out.stats.depth_steps, last_steps) << px;
    last_mae = std::max(last_mae, mae);
    last_steps = out.stats.depth_steps;
  }
  EXPECT_GT(last_mae, first_mae + 1);  // a large tolerance is visibly coarser
}

// The extremes of the domain render without overflow (the sanitizer build runs this too), and
// the domain's ends are refused naming the field.
TEST(ToleranceSweep, ExtremeTolerancesRenderAndTheDomainIsChecked) {
  const HillLayouts layouts(true);
  for (const Terrain* terrain : layouts.all())
    for (double px : {1e-6, 1e6})
      for (const char* preset : {"fast", "balanced"}) {
        Camera cam = hills_camera();
        cam.distance = 5000;
        const RenderOutput out = render(*terrain, cam, {}, with_tolerance(preset, px));
        EXPECT_GT(out.stats.depth_steps, 0u);
      }
  const auto flat = flat_terrain(64, 64, 10, true);
  for (double bad : {0.0, -1.0, 1e6 * 1.0000001, double(NAN), double(INFINITY)}) {
    try {
      render(*flat, hills_camera(), {}, with_tolerance("fast", bad));
      ADD_FAILURE() << bad << " was accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.subject(), "quality.tolerance");
    }
  }
  // `reference` ignores a valid tolerance: the same exact image.
  Camera small = hills_camera();
  small.width = 64;
  small.height = 40;
  const auto hills = hills_terrain(128, true);
  EXPECT_TRUE(render(*hills, small, {}, with_tolerance("reference", 8)).image.rgb ==
              render(*hills, small, {}, quality_preset("reference")).image.rgb);
}
