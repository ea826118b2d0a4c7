// Numeric extremes through an on-disk dataset (PNG tiles, manifest, tile cache) rather than a
// terrain in memory: a 16-bit height of 65535 seen from altitude 0, and camera positions of 1e15
// cells on a periodic multi-tile dataset.
#include <numbers>
#include "extremes_support.hpp"

using namespace voxel;
using namespace voxel::test;

// A DEM of 0 m with one row of 65535 m, 1 m cells, ingested at 16 bits: scale (65535 - 0) / 65535
// = 1 m, so the wall's code is exactly 65535. Tolerances: the stored code is 65535 and reads back
// as 65535 m within half a step; seen from altitude 0 fifty cells away every row above the horizon
// is wall, at a depth in [48, 51] cells (the bilinear wall spans y in [9.5, 11.5]); depths sane.
TEST(ExtremesDataset, Height65535AtAltitudeZeroThroughAnIngestedDataset) {
  TempDir dir;
  write_geotiff(dir / "wall.tif", 64, 64, {500000, 1, 0, 8600000, 0, -1}, "EPSG:32633",
                [](int, int j) { return j == 10 ? 65535.0 : 0.0; });
  IngestOptions o{.dem = dir / "wall.tif", .out = dir / "wall", .bits = 16};
  IngestResult r = ingest(o);
  EXPECT_DOUBLE_EQ(r.scale, 1.0);
  auto terrain = open_dataset(o.out, std::make_shared<TileCache>());
  auto tile = terrain->tile(0, 0, 0);
  EXPECT_EQ(tile->code[10 * 64 + 5], 65535);
  EXPECT_EQ(tile->code[30 * 64 + 5], 0);
  EXPECT_NEAR(terrain->info().offset + terrain->info().scale * tile->code[10 * 64 + 5], 65535, 0.5);
  Camera c{.x = 32, .y = 60, .z = 0, .width = 32, .height = 32, .distance = 100};
  for (const std::string q : {"fast", "balanced", "high", "reference"}) {
    const auto t0 = std::chrono::steady_clock::now();
    RenderOutput out = render(*terrain, c, flat_sky(), quality_preset(q), depth_too());
    EXPECT_LT(seconds_since(t0), 20.0) << q;
    expect_sane_depths(out, c.distance, q);
    for (int row = 0; row < c.height / 2; ++row) {
      ASSERT_FALSE(is_sky(out.image, 16, row)) << q << " row " << row;
      EXPECT_GE(out.depth.at(16, row), 48.0) << q << " row " << row;
      EXPECT_LE(out.depth.at(16, row), 51.0) << q << " row " << row;
    }
  }
}

// A periodic 512 x 384 dataset in 128-sample tiles (4 x 3 tiles, several levels), written by
// ingest --periodic. Tolerance: bit-identical images between a camera at 1e15 cells (and 1e15 + 0.5)
// and the same camera reduced exactly (fmod) into the map, for the sweeps and the reference; the
// exact surface height at those points is identical too.
TEST(ExtremesDataset, FloatPrecisionAt1e15CellsOnAPeriodicTiledDataset) {
  TempDir dir;
  write_geotiff(dir / "hills.tif", 512, 384, {500000, 10, 0, 8600000, 0, -10}, "EPSG:32633", [](int i, int j) {
    return 300 + 120 * std::sin(2 * std::numbers::pi * i / 512.0 * 3) * std::cos(2 * std::numbers::pi * j / 384.0 * 2) +
           0.37 * ((i * 7 + j * 13) % 11);
  });
  IngestOptions o{.dem = dir / "hills.tif", .out = dir / "hills", .tile = 128, .periodic = true};
  ingest(o);
  auto terrain = open_dataset(o.out, std::make_shared<TileCache>());
  ASSERT_TRUE(terrain->info().periodic);
  ASSERT_GT(terrain->info().tiles_x(0) * terrain->info().tiles_y(0), 4);
  const double ground = terrain_height_cells(*terrain, 100.5, 200.5);
  ASSERT_TRUE(std::isfinite(ground));
  for (double big : {1e12, 1e15}) {
    Camera far{.x = big,
               .y = big + 0.5,
               .z = ground + 20,
               .heading_deg = 33,
               .pitch_deg = -10,
               .width = 64,
               .height = 40,
               .distance = 600};
    Camera near = far;
    near.x = std::fmod(far.x, 512.0);
    near.y = std::fmod(far.y, 384.0);
    EXPECT_EQ(terrain_height_cells(*terrain, far.x, far.y), terrain_height_cells(*terrain, near.x, near.y)) << big;
    for (const std::string q : {"fast", "balanced", "reference"}) {
      Quality quality = quality_preset(q);
      if (quality.reference) quality.supersample = 1;  // keeps the test fast; the march is the same
      RenderOutput a = render(*terrain, near, {}, quality, depth_too()),
                   b = render(*terrain, far, {}, quality, depth_too());
      expect_sane_depths(b, far.distance, q);
      EXPECT_EQ(a.image.rgb, b.image.rgb) << q << " at " << big;
      EXPECT_EQ(a.depth.depth, b.depth.depth) << q << " at " << big;
    }
  }
}
