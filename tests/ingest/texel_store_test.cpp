// Ingest writes the dataset's texel store (issue 27): a dataset just ingested answers its first
// `fast` view from the store, decoding no PNG, with the pixels of a view from decoded tiles; and
// opening a dataset reads its manifest only, whatever its number of tiles.
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "ingest_test_support.hpp"
#include "voxel/render/dataset.hpp"
#include "voxel/render/render.hpp"

namespace {

using namespace ingest_test;

class TexelStoreAtIngest : public Scratch {};

// A hilly DEM of 300 x 200 samples with a nodata bay that reaches the edge (never filled).
std::string hilly_dem(const std::string& path) {
  write_dem(
      path, 300, 200, {500000, 30, 0, 7000000, 0, -30}, "EPSG:32633",
      [](int i, int j) { return i < 40 && j < 60 ? -9999.0 : 400 + 300 * std::sin(i * 0.03) * std::cos(j * 0.05); },
      -9999.0);
  return path;
}

voxel::RenderOutput fast_view(const voxel::Terrain& t) {
  voxel::Camera c{
      .x = 150, .y = 190, .z = 1500, .heading_deg = 10, .pitch_deg = -25, .width = 320, .height = 180, .distance = 400};
  return voxel::render(t, c, voxel::Scene{}, voxel::quality_preset("fast"));
}

TEST_F(TexelStoreAtIngest, FirstViewReadsTheStoreAndDecodesNoPng) {
  const std::string dem = hilly_dem(path("dem.tif"));
  for (auto nodata_as : {voxel::NodataAs::void_, voxel::NodataAs::sea}) {
    const std::string out = path(nodata_as == voxel::NodataAs::sea ? "sea" : "void");
    voxel::IngestOptions o{.dem = dem, .out = out, .tile = 64};
    o.nodata_as = nodata_as;
    voxel::ingest(o);
    ASSERT_TRUE(fs::exists(fs::path(out) / ".tilestore" / "L0.texels")) << out;
    auto fresh = voxel::open_dataset(out, std::make_shared<voxel::TileCache>());
    const voxel::RenderOutput stored = fast_view(*fresh);
    const auto texels = voxel::texel_store_stats(*fresh), tiles = voxel::tile_store_stats(*fresh);
    EXPECT_GT(texels.hits, 0u) << out;
    EXPECT_EQ(texels.fills, 0u) << out << ": a tile was packed from its PNGs";
    EXPECT_EQ(texels.rebuilds + texels.repairs, 0u) << out << ": the ingest's store was not taken as current";
    EXPECT_EQ(tiles.hits + tiles.fills, 0u) << out << ": a tile was decoded";
    EXPECT_EQ(fresh->tiles_loaded(), texels.hits) << out;
    // The same view from the PNGs alone (no store): the same pixels.
    ::setenv("VOXEL_TILE_STORE", "off", 1);
    auto decoded = voxel::open_dataset(out, std::make_shared<voxel::TileCache>());
    const voxel::RenderOutput from_png = fast_view(*decoded);
    ::unsetenv("VOXEL_TILE_STORE");
    EXPECT_TRUE(stored.image.rgb == from_png.image.rgb) << out;
  }
}

TEST_F(TexelStoreAtIngest, NoStoreWhenTheStoreIsOff) {
  ::setenv("VOXEL_TILE_STORE", "off", 1);
  voxel::IngestOptions o{.dem = hilly_dem(path("dem.tif")), .out = path("ds"), .tile = 64};
  voxel::ingest(o);
  ::unsetenv("VOXEL_TILE_STORE");
  EXPECT_FALSE(fs::exists(fs::path(path("ds")) / ".tilestore"));
}

// /proc/self/io: read calls and bytes read by this process so far.
std::pair<long, long> reads_so_far() {
  std::ifstream f("/proc/self/io");
  std::string key;
  long v = 0, syscr = -1, rchar = -1;
  while (f >> key >> v) {
    if (key == "syscr:") syscr = v;
    if (key == "rchar:") rchar = v;
  }
  return {syscr, rchar};
}

// A dataset of tiles_x x tiles_y tiles of 256 (only its manifest: no tile is ever read here).
std::string manifest_only(const std::string& dir, int tiles_x, int tiles_y) {
  voxel::Manifest m;
  m.width = tiles_x * 256;
  m.height = tiles_y * 256;
  m.tile_size = 256;
  m.levels = 1;
  m.scale = 0.1;
  fs::create_directories(dir);
  std::ofstream(fs::path(dir) / "manifest.json") << m.to_json().dump(2) << "\n";
  return dir;
}

TEST_F(TexelStoreAtIngest, OpeningADatasetOf100000TilesReadsWhatOneOf100Reads) {
  const std::string small = manifest_only(path("small"), 10, 10), big = manifest_only(path("big"), 400, 250);
  auto cost = [](const std::string& dir) {
    const auto before = reads_so_far();
    auto t = voxel::open_dataset(dir, std::make_shared<voxel::TileCache>());
    const auto after = reads_so_far();
    EXPECT_GE(t->info().tiles_x(0) * t->info().tiles_y(0), 100);
    return std::pair{after.first - before.first, after.second - before.second};
  };
  cost(small);  // the first open loads what any open needs once (locale, allocator)
  const auto [small_calls, small_bytes] = cost(small);
  const auto [big_calls, big_bytes] = cost(big);
  ASSERT_GE(small_calls, 1) << "/proc/self/io counts nothing here";
  EXPECT_EQ(big_calls, small_calls);
  // The manifests differ only in their width and height digits.
  EXPECT_LE(std::abs(big_bytes - small_bytes), 16) << big_bytes << " against " << small_bytes;
}

}  // namespace
