// PinnedView's per-tile tables (renderer/src/level_view.hpp, LevelGrid::box): a view's tables
// cover the box of the tiles it wants, so what a view allocates and clears does not grow with the
// dataset (docs/scale.md, "A per-view cost that grows with the dataset"), on bounded maps and on
// periodic ones where the box crosses the seam; and a read outside the box is a tile the view did
// not pin (the coarsest level's texel, no block bounds), as a read of an unpinned tile was. The
// reference's slope blocks likewise cover a box around the pinned tiles.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "level_view.hpp"
#include "tiled_hills.hpp"
#include "voxel/render/camera.hpp"
#include "voxel/render/quality.hpp"

using namespace voxel;
using namespace voxel::test;

namespace {

// A 1280 x 720 `fast` view over the ground near (x, y); want_level does not read heights, so the
// same camera wants the same tiles (relative to it) over hills of any size.
std::size_t table_slots(const Terrain& terrain, double x, double y, double heading_deg, std::size_t* wanted) {
  const Camera camera{.x = x,
                      .y = y,
                      .z = 120,
                      .heading_deg = heading_deg,
                      .pitch_deg = -15,
                      .width = 1280,
                      .height = 720,
                      .distance = 2000};
  const PinnedView pinned(terrain, camera, View(camera), quality_preset("fast"), 1.0, 1);
  *wanted = pinned.tiles_pinned();
  return pinned.table_slots();
}

std::size_t level_tiles(const TerrainInfo& info) {
  std::size_t n = 0;
  for (int k = 0; k < info.levels; ++k) n += std::size_t(info.tiles_x(k)) * info.tiles_y(k);
  return n;
}

}  // namespace

TEST(PinnedView, TablesDoNotGrowWithTheDatasetsTileCount) {
  // 8192^2 and 65536^2 samples in tiles of 64 over four levels: 21 760 and 1 392 640 tiles.
  for (bool periodic : {false, true}) {
    SCOPED_TRACE(periodic ? "periodic" : "bounded");
    const TiledHills small(8192, 8192, periodic), big(65536, 65536, periodic);
    // Bounded: a view inside both. Periodic: at x = 10 looking west, across the seam x = 0.
    const double x = periodic ? 10 : 4000, heading = periodic ? 270 : 30;
    std::size_t wanted_small = 0, wanted_big = 0;
    const std::size_t small_slots = table_slots(small, x, 4000, heading, &wanted_small);
    const std::size_t big_slots = table_slots(big, x, 4000, heading, &wanted_big);
    EXPECT_EQ(wanted_big, wanted_small);
    EXPECT_EQ(big_slots, small_slots) << "the tables grew with the dataset";
    // A box per level around what the view wants (739 and 619 slots for 344 and 303 tiles here),
    // not the level: tables over every tile were 21 764 and 1 392 644 slots.
    EXPECT_LE(small_slots, 4 * wanted_small) << wanted_small << " tiles wanted";
    EXPECT_LT(big_slots * 1000, level_tiles(big.info()));
  }
}

TEST(PinnedView, ReferenceSlopeBlocksDoNotGrowWithTheDataset) {
  // The reference's slope bounds, per 8 x 8 samples: over the pinned tiles' box, not level 0
  // (65536^2 has 67 M such blocks, 268 MB in two arrays of floats).
  for (bool periodic : {false, true}) {
    SCOPED_TRACE(periodic ? "periodic" : "bounded");
    const TiledHills small(8192, 8192, periodic), big(65536, 65536, periodic);
    const Camera camera{.x = periodic ? 10 : 4000,
                        .y = 4000,
                        .z = 120,
                        .heading_deg = periodic ? 270.0 : 30.0,
                        .pitch_deg = -15,
                        .width = 160,
                        .height = 90,
                        .distance = 300};
    std::size_t kept[2];
    int n = 0;
    for (const TiledHills* hills : {&small, &big}) {
      PinnedView pinned(*hills, camera, View(camera), quality_preset("reference"), 1.0, 1);
      pinned.pin_tiles();
      pinned.build_slope_blocks();
      EXPECT_GT(pinned.lipschitz(), 0);
      kept[n++] = pinned.slope_blocks_kept();
    }
    EXPECT_EQ(kept[1], kept[0]);
    EXPECT_LT(kept[0], std::size_t(8192 / 8) * (8192 / 8) / 10);
  }
}

TEST(PinnedView, AReadOutsideTheBoxIsATileNotPinned) {
  for (bool periodic : {false, true}) {
    SCOPED_TRACE(periodic ? "periodic" : "bounded");
    // 4096^2 in tiles of 64: the coarsest level (512^2, 64 tiles) is not pinned whole.
    const TiledHills hills(4096, 4096, periodic);
    const Camera camera{.x = 1000, .y = 1000, .z = 120, .pitch_deg = -15, .width = 320, .height = 180, .distance = 300};
    PinnedView pinned(hills, camera, View(camera), quality_preset("fast"), 1.0, 1);
    pinned.pin_texels();
    const int last = pinned.levels() - 1;
    EXPECT_NE(pinned.texel_at(0, 1000, 900), nullptr) << "a sample in view";
    EXPECT_TRUE(std::isfinite(pinned.max_code(0, 992, 1007, 896, 911)));
    // Far from the view at every level: no texel (its fallback, the coarsest level, is not
    // pinned there either) and no bound of the codes.
    for (int k = 0; k <= last; ++k) {
      const std::int64_t i = 3500 >> k, j = 3000 >> k;
      EXPECT_EQ(pinned.texel_at(k, i, j), nullptr) << "level " << k;
      EXPECT_EQ(pinned.max_code(k, i, i + 15, j, j + 15), INFINITY) << "level " << k;
    }
    // A small coarsest level is pinned whole: a read outside the box of level 0 falls back to it.
    const TiledHills small(512, 512, periodic);
    PinnedView view(small, camera, View(camera), quality_preset("fast"), 1.0, 1);
    view.pin_texels();
    const int top = view.levels() - 1;
    ASSERT_NE(view.texel_at(top, 480 >> top, 20 >> top), nullptr);
    EXPECT_EQ(view.texel_at(0, 480, 20), view.texel_at(top, 480 >> top, 20 >> top));
  }
}
