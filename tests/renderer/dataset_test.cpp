// Datasets on disk: what DatasetWriter writes, open_dataset reads back, renders as the same
// terrain held in memory, and loads lazily: a view reads only the tiles it touches.
#include <gtest/gtest.h>

#include "image_metrics.hpp"
#include "temp_dir.hpp"
#include "test_terrain.hpp"
#include "voxel/ingest/dataset_writer.hpp"
#include "voxel/render/dataset.hpp"
#include "voxel/render/png.hpp"
#include "voxel/render/render.hpp"

using namespace voxel;
using namespace voxel::test;

namespace {

struct Raster {
  int w, h;
  std::vector<std::uint16_t> code;
  std::vector<Rgb> color;
};

Raster make_raster(int w, int h) {
  Raster r{w, h, std::vector<std::uint16_t>(std::size_t(w) * h), std::vector<Rgb>(std::size_t(w) * h)};
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      double z = 300 + 200 * std::sin(i * 0.05) * std::cos(j * 0.04) + 30 * std::sin((i + 2 * j) * 0.3);
      r.code[std::size_t(j) * w + i] = std::uint16_t(z * 10);
      r.color[std::size_t(j) * w + i] = {std::uint8_t(i % 256), std::uint8_t(j % 256), std::uint8_t(z / 3)};
    }
  return r;
}

Raster halve(const Raster& f) {
  Raster c{(f.w + 1) / 2, (f.h + 1) / 2, {}, {}};
  c.code.resize(std::size_t(c.w) * c.h);
  c.color.resize(c.code.size());
  for (int j = 0; j < c.h; ++j)
    for (int i = 0; i < c.w; ++i) {
      int fi = std::min(2 * i, f.w - 1), fj = std::min(2 * j, f.h - 1);
      c.code[std::size_t(j) * c.w + i] = f.code[std::size_t(fj) * f.w + fi];
      c.color[std::size_t(j) * c.w + i] = f.color[std::size_t(fj) * f.w + fi];
    }
  return c;
}

// Writes `r` as a dataset of tile_size 64 with `levels` levels (scale 0.1 m, cell 1 m).
std::string write_dataset(const TempDir& dir, const Raster& r0, int levels) {
  Manifest m{.width = r0.w,
             .height = r0.h,
             .tile_size = 64,
             .levels = levels,
             .scale = 0.1,
             .offset = 0,
             .min_m = 0,
             .max_m = 600};
  DatasetWriter writer(dir / "terrain", m, false);
  Raster r = r0;
  TerrainInfo info = m.info("terrain");
  for (int k = 0; k < levels; ++k, r = halve(r))
    for (int ty = 0; ty < info.tiles_y(k); ++ty)
      for (int tx = 0; tx < info.tiles_x(k); ++tx) {
        int w = std::min(64, r.w - tx * 64), h = std::min(64, r.h - ty * 64);
        GreyImage g{.width = w, .height = h, .bits = 16};
        Image c(w, h);
        for (int j = 0; j < h; ++j)
          for (int i = 0; i < w; ++i) {
            std::size_t src = std::size_t(ty * 64 + j) * r.w + tx * 64 + i;
            g.value.push_back(r.code[src]);
            std::uint8_t* p = c.pixel(i, j);
            p[0] = r.color[src].r, p[1] = r.color[src].g, p[2] = r.color[src].b;
          }
        writer.write_tile(k, tx, ty, g, c);
      }
  writer.commit(m);
  return dir / "terrain";
}

Camera corner_camera() {
  Camera c{.x = 20, .y = 280};
  c.z = 90;  // cells = metres here
  c.heading_deg = 45;
  c.pitch_deg = -10;
  c.width = 120;
  c.height = 80;
  c.distance = 150;
  return c;
}

}  // namespace

TEST(Dataset, ManifestRoundTripsWithExtraKeys) {
  TempDir dir;
  Raster r = make_raster(130, 70);
  auto ds = write_dataset(dir, r, 2);
  Manifest m = read_manifest(ds);
  EXPECT_EQ(m.width, 130);
  EXPECT_EQ(m.height, 70);
  EXPECT_EQ(m.levels, 2);
  EXPECT_DOUBLE_EQ(m.scale, 0.1);
  EXPECT_EQ(m.to_json()["format"], "voxel-dataset");
  EXPECT_TRUE(std::filesystem::exists(tile_path(ds, 1, 1, 0, true)));
  EXPECT_FALSE(std::filesystem::exists(tile_path(ds, 1, 2, 0, true)));
}

TEST(Dataset, RendersExactlyAsTheSameTerrainInMemory) {
  TempDir dir;
  Raster r = make_raster(300, 300);
  auto ds = open_dataset(write_dataset(dir, r, 3), std::make_shared<TileCache>());
  auto mem = make_memory_terrain(r.w, r.h, r.code, r.color, 0.1, 0, false, "memory");
  // Level 0 only (the two pyramids differ by construction), read nearest and bilinear: the sweep
  // reads a tiled level in runs of one tile (sampler.hpp), which must give the single map's pixels.
  Quality level0 = quality_preset("balanced"), nearest0 = quality_preset("fast");
  level0.lod_bias = nearest0.lod_bias = -1e9;
  // From above the hills (the corner camera is inside one: every column fills at the first step),
  // so that the ground lines cross many tile edges.
  Camera above = corner_camera();
  above.z = 700;
  above.pitch_deg = -35;
  above.distance = 400;
  for (Quality q : {level0, nearest0, quality_preset("reference")}) {
    q.supersample = 1;
    Image a = render(*ds, above, {}, q).image, b = render(*mem, above, {}, q).image;
    EXPECT_EQ(a.rgb, b.rgb) << q.name;
  }
}

TEST(Dataset, AViewReadsOnlyTheTilesItTouches) {
  TempDir dir;
  Raster r = make_raster(640, 640);  // 10 x 10 tiles at level 0
  auto path = write_dataset(dir, r, 4);
  auto ds = open_dataset(path, std::make_shared<TileCache>());
  RenderOutput out = render(*ds, corner_camera(), {}, quality_preset("fast"));
  // The frustum spans ~150 cells from a corner: a handful of level-0 tiles plus coarse ones.
  EXPECT_GT(ds->tiles_loaded(), 0u);
  EXPECT_LT(ds->tiles_loaded(), 20u) << "of " << 100 + 25 + 9 + 4 << " tiles";
  EXPECT_EQ(out.stats.tiles_used, ds->tiles_loaded());
  // The same view again: everything from the cache.
  render(*ds, corner_camera(), {}, quality_preset("fast"));
  EXPECT_EQ(out.stats.tiles_used, ds->tiles_loaded());
}

TEST(Dataset, TileCacheKeepsToItsBudget) {
  TempDir dir;
  Raster r = make_raster(640, 640);
  auto path = write_dataset(dir, r, 4);
  const std::uint64_t tile_bytes = 64 * 64 * 5;
  auto cache = std::make_shared<TileCache>(3 * tile_bytes);
  auto ds = open_dataset(path, cache);
  Camera c = corner_camera();
  for (double x : {20.0, 300.0, 600.0}) {
    c.x = x;
    render(*ds, c, {}, quality_preset("fast"));
    EXPECT_LE(cache->stats().bytes, 3 * tile_bytes);
  }
  EXPECT_GT(cache->stats().evictions, 0u);
}
