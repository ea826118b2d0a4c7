// The fast tile store beneath a dataset: tiles read from it equal the PNG tiles; a corrupt tile
// (bytes failing their checksum) is decoded again and rewritten; a stale store (the dataset's
// manifest changed) or a corrupt header is rebuilt. The same for the texel store beside it (the
// sweep's packed tiles), and a render from it equals one from decoded tiles.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "temp_dir.hpp"
#include "voxel/ingest/dataset_writer.hpp"
#include "voxel/render/dataset.hpp"
#include "voxel/render/png.hpp"
#include "voxel/render/render.hpp"
#include "voxel/render/texel.hpp"

using namespace voxel;

namespace {

// 201 x 151 samples, tile 64, 2 levels: 12 + 4 tiles with varied heights and colours; the corner
// tile of level 0 is 9 x 23 samples, an odd count, so that a tile's codes (2 bytes a sample) end
// inside a checksum word and the colours read after them complete it (tile_store.cpp).
std::string write_small_dataset(const test::TempDir& dir) {
  Manifest m{.width = 201, .height = 151, .tile_size = 64, .levels = 2, .scale = 0.1, .max_m = 6553.5};
  DatasetWriter writer(dir / "ds", m, false);
  const TerrainInfo info = m.info("ds");
  for (int k = 0; k < m.levels; ++k)
    for (int ty = 0; ty < info.tiles_y(k); ++ty)
      for (int tx = 0; tx < info.tiles_x(k); ++tx) {
        const int w = std::min(64, info.level_width(k) - tx * 64), h = std::min(64, info.level_height(k) - ty * 64);
        GreyImage g{.width = w, .height = h, .bits = 16};
        Image c(w, h);
        for (int j = 0; j < h; ++j)
          for (int i = 0; i < w; ++i) {
            g.value.push_back(std::uint16_t((i * 131 + j * 71 + k * 7 + tx * 13 + ty * 17) % 65536));
            std::uint8_t* p = c.pixel(i, j);
            p[0] = std::uint8_t(i * 3 + tx), p[1] = std::uint8_t(j * 5 + ty), p[2] = std::uint8_t(k * 40 + i + j);
          }
        writer.write_tile(k, tx, ty, g, c);
      }
  writer.commit(m);
  return dir / "ds";
}

// Every tile of a freshly opened dataset (its own cache, so nothing is shared between opens).
std::vector<std::shared_ptr<const Tile>> all_tiles(const std::shared_ptr<Terrain>& t) {
  std::vector<std::shared_ptr<const Tile>> out;
  for (int k = 0; k < t->info().levels; ++k)
    for (int ty = 0; ty < t->info().tiles_y(k); ++ty)
      for (int tx = 0; tx < t->info().tiles_x(k); ++tx) out.push_back(t->tile(k, tx, ty));
  return out;
}

void expect_same_tiles(const std::vector<std::shared_ptr<const Tile>>& a,
                       const std::vector<std::shared_ptr<const Tile>>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i]->w, b[i]->w) << i;
    EXPECT_EQ(a[i]->code, b[i]->code) << "tile " << i;
    EXPECT_TRUE(a[i]->color == b[i]->color) << "tile " << i;
  }
}

std::shared_ptr<Terrain> open(const std::string& dir) { return open_dataset(dir, std::make_shared<TileCache>()); }

// A store's counts after reading all `n` slots once, one of them scribbled on: that one found
// bad, made again and written back, every other one read from the store.
void expect_one_repair(const TileStoreStats& s, std::size_t n) {
  EXPECT_EQ(s.repairs, 1u);
  EXPECT_EQ(s.fills, 1u);
  EXPECT_EQ(s.hits, n - 1);
}

// Overwrites `n` bytes at `offset` of a file with 0xA5.
void scribble(const std::string& path, std::uint64_t offset, int n) {
  int fd = ::open(path.c_str(), O_RDWR);
  ASSERT_GE(fd, 0) << path;
  std::vector<char> junk(std::size_t(n), char(0xA5));
  ASSERT_EQ(::pwrite(fd, junk.data(), junk.size(), off_t(offset)), n);
  ::close(fd);
}

// The same dataset re-described: a new manifest (new content hash, inode and mtime), the same tiles.
void redescribe(const std::string& ds) {
  std::string text;
  {
    std::ifstream f(ds + "/manifest.json");
    text.assign(std::istreambuf_iterator<char>(f), {});
  }
  std::filesystem::remove(ds + "/manifest.json");
  std::ofstream(ds + "/manifest.json") << text.substr(0, text.rfind('}')) << ", \"note\": \"re-described\"}\n";
}

}  // namespace

TEST(TileStore, ASecondOpenReadsTheStoreAndGetsThePngTiles) {
  test::TempDir dir;
  const std::string ds = write_small_dataset(dir);
  auto first = open(ds);
  auto decoded = all_tiles(first);
  TileStoreStats s1 = tile_store_stats(*first);
  EXPECT_EQ(s1.fills, decoded.size());
  EXPECT_EQ(s1.hits, 0u);
  EXPECT_EQ(s1.rebuilds, 2u);  // one file per level, created
  EXPECT_TRUE(std::filesystem::exists(ds + "/.tilestore/L0.tiles"));
  auto second = open(ds);
  auto stored = all_tiles(second);
  TileStoreStats s2 = tile_store_stats(*second);
  EXPECT_EQ(s2.hits, stored.size());
  EXPECT_EQ(s2.fills + s2.repairs + s2.rebuilds, 0u);
  expect_same_tiles(decoded, stored);
}

TEST(TileStore, ACorruptTileIsDecodedAgainAndRewritten) {
  test::TempDir dir;
  const std::string ds = write_small_dataset(dir);
  auto truth = all_tiles(open(ds));
  // Tile (0, 0) of level 0 starts at the first slot, after the 4 KiB header and 4 KiB of records.
  scribble(ds + "/.tilestore/L0.tiles", 4096 + 4096 + 1000, 64);
  auto repaired = open(ds);
  expect_same_tiles(truth, all_tiles(repaired));
  expect_one_repair(tile_store_stats(*repaired), truth.size());
  auto again = open(ds);
  all_tiles(again);
  EXPECT_EQ(tile_store_stats(*again).repairs, 0u);
  EXPECT_EQ(tile_store_stats(*again).hits, truth.size());
}

TEST(TileStore, AStaleStoreIsRebuiltWhenTheManifestChanges) {
  test::TempDir dir;
  const std::string ds = write_small_dataset(dir);
  auto truth = all_tiles(open(ds));
  redescribe(ds);
  auto reopened = open(ds);
  expect_same_tiles(truth, all_tiles(reopened));
  TileStoreStats s = tile_store_stats(*reopened);
  EXPECT_EQ(s.rebuilds, 2u);
  EXPECT_EQ(s.hits, 0u);
  EXPECT_EQ(s.fills, truth.size());
}

TEST(TileStore, ACorruptHeaderRebuildsTheLevelFile) {
  test::TempDir dir;
  const std::string ds = write_small_dataset(dir);
  auto truth = all_tiles(open(ds));
  scribble(ds + "/.tilestore/L1.tiles", 0, 8);  // the magic
  auto reopened = open(ds);
  expect_same_tiles(truth, all_tiles(reopened));
  TileStoreStats s = tile_store_stats(*reopened);
  EXPECT_EQ(s.rebuilds, 1u);
  EXPECT_EQ(s.fills, 4u);  // level 1's tiles, decoded again
}

TEST(TileStore, FillingItReadsEveryTileOnce) {
  test::TempDir dir;
  const std::string ds = write_small_dataset(dir);
  TileStoreStats s = fill_tile_store(ds, 2);
  EXPECT_EQ(s.fills, 16u);
  EXPECT_EQ(fill_tile_store(ds, 2).hits, 16u);
}

namespace {

// What a view without a sea level packs under, and what the texel store holds.
TexelMap default_map(const Terrain& t) { return texel_map(t.info(), std::nullopt, Scene{}.water); }

// Every tile's texels from `t` under `map`.
std::vector<std::shared_ptr<const PackedTile>> all_texels(const std::shared_ptr<Terrain>& t, const TexelMap& map) {
  std::vector<std::shared_ptr<const PackedTile>> out;
  for (int k = 0; k < t->info().levels; ++k)
    for (int ty = 0; ty < t->info().tiles_y(k); ++ty)
      for (int tx = 0; tx < t->info().tiles_x(k); ++tx) out.push_back(t->texels(k, tx, ty, map));
  return out;
}

// The texels match the decoded tiles packed under the map, texel for texel.
void expect_packed(const std::vector<std::shared_ptr<const Tile>>& tiles,
                   const std::vector<std::shared_ptr<const PackedTile>>& texels, const TexelMap& map) {
  ASSERT_EQ(tiles.size(), texels.size());
  for (std::size_t i = 0; i < tiles.size(); ++i) {
    PackedTile want = pack_tile(*tiles[i], map);
    ASSERT_EQ(texels[i]->w, want.w) << i;
    ASSERT_EQ(texels[i]->h, want.h) << i;
    const std::size_t n = std::size_t(want.w) * want.h;
    EXPECT_EQ(std::memcmp(texels[i]->texel.get(), want.texel.get(), n * sizeof(Texel)), 0) << "tile " << i;
  }
}

}  // namespace

TEST(TexelStore, ASecondOpenReadsTheTexelsItPackedAndTheyEqualThePngTiles) {
  test::TempDir dir;
  const std::string ds = write_small_dataset(dir);
  auto first = open(ds);
  const TexelMap map = default_map(*first);
  auto packed = all_texels(first, map);
  EXPECT_EQ(texel_store_stats(*first).fills, packed.size());
  EXPECT_EQ(texel_store_stats(*first).hits, 0u);
  EXPECT_TRUE(std::filesystem::exists(ds + "/.tilestore/L0.texels"));
  auto second = open(ds);
  auto stored = all_texels(second, map);
  TileStoreStats s = texel_store_stats(*second);
  EXPECT_EQ(s.hits, stored.size());
  EXPECT_EQ(s.fills + s.repairs + s.rebuilds, 0u);
  EXPECT_EQ(tile_store_stats(*second).hits + tile_store_stats(*second).fills, 0u);  // no tile decoded or read
  expect_packed(all_tiles(open(ds)), stored, map);
}

TEST(TexelStore, ACorruptSlotIsPackedAgainAndRewritten) {
  test::TempDir dir;
  const std::string ds = write_small_dataset(dir);
  auto truth = all_tiles(open(ds));
  all_texels(open(ds), default_map(*open(ds)));  // fills the texel store
  // Tile (0, 0) of level 0: the first slot, after the 4 KiB header and 4 KiB of records.
  scribble(ds + "/.tilestore/L0.texels", 4096 + 4096 + 1000, 64);
  auto repaired = open(ds);
  const TexelMap map = default_map(*repaired);
  expect_packed(truth, all_texels(repaired, map), map);
  expect_one_repair(texel_store_stats(*repaired), truth.size());
  auto again = open(ds);
  all_texels(again, map);
  EXPECT_EQ(texel_store_stats(*again).repairs, 0u);
  EXPECT_EQ(texel_store_stats(*again).hits, truth.size());
}

TEST(TexelStore, AStaleOrCorruptLevelFileIsRebuilt) {
  test::TempDir dir;
  const std::string ds = write_small_dataset(dir);
  auto truth = all_tiles(open(ds));
  all_texels(open(ds), default_map(*open(ds)));
  scribble(ds + "/.tilestore/L1.texels", 0, 8);  // the magic
  auto reopened = open(ds);
  const TexelMap map = default_map(*reopened);
  expect_packed(truth, all_texels(reopened, map), map);
  EXPECT_EQ(texel_store_stats(*reopened).rebuilds, 1u);
  EXPECT_EQ(texel_store_stats(*reopened).fills, 4u);  // level 1's tiles, packed again
  redescribe(ds);                                     // every level file is stale
  auto restated = open(ds);
  expect_packed(truth, all_texels(restated, map), map);
  EXPECT_EQ(texel_store_stats(*restated).rebuilds, 2u);
  EXPECT_EQ(texel_store_stats(*restated).hits, 0u);
}

TEST(TexelStore, AnotherMapIsPackedFromTheTilesNotTheStore) {
  test::TempDir dir;
  const std::string ds = write_small_dataset(dir);
  auto first = open(ds);
  all_texels(first, default_map(*first));
  auto second = open(ds);
  const TexelMap sea = texel_map(second->info(), 3000.0, Rgb{10, 20, 30});
  ASSERT_FALSE(sea == default_map(*second));
  expect_packed(all_tiles(open(ds)), all_texels(second, sea), sea);
  EXPECT_EQ(texel_store_stats(*second).hits + texel_store_stats(*second).fills, 0u);
}

TEST(TexelStore, AViewFromTheStoreIsTheViewFromDecodedTiles) {
  Camera c{
      .x = 100, .y = 140, .z = 200, .heading_deg = 5, .pitch_deg = -30, .width = 160, .height = 120, .distance = 300};
  Scene scene{.vertical_exaggeration = 0.02};
  for (const char* preset : {"fast", "balanced"}) {
    test::TempDir dir;  // a dataset of its own per preset: the first view packs from decoded tiles
    const std::string ds = write_small_dataset(dir);
    Quality q = quality_preset(preset);
    auto decoded = open(ds);  // fills the stores as it goes
    RenderOutput a = render(*decoded, c, scene, q);
    EXPECT_EQ(texel_store_stats(*decoded).hits, 0u) << preset;
    EXPECT_GT(texel_store_stats(*decoded).fills, 0u) << preset;
    auto stored = open(ds);
    RenderOutput b = render(*stored, c, scene, q);
    EXPECT_GT(texel_store_stats(*stored).hits, 0u) << preset;
    EXPECT_EQ(tile_store_stats(*stored).hits + tile_store_stats(*stored).fills, 0u) << preset;
    EXPECT_TRUE(a.image.rgb == b.image.rgb) << preset;
  }
}
