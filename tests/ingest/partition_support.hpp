#pragma once
// Shared by the partitioned-ingest tests (partition_test, slurm_partition_test): the DEM with
// voids they ingest, and the dataset compare (sha256 of every file).
#include <cmath>
#include <string>
#include <vector>

#include "ingest_test_support.hpp"
#include "support/run_command.hpp"
#include "voxel/render/render.hpp"

namespace ingest_test {

inline std::string quoted(const std::string& p) { return "'" + p + "'"; }

// The sha256 of every file of a dataset, by relative path (one line each, sorted). The texel
// store's files (.tilestore/) from byte 4096 on: their 4096-byte header holds the version key,
// which names the manifest's inode and mtime (so differs between any two ingests); that the key
// is the committed manifest's is checked by a reader (expect_store_current).
inline std::string file_hashes(const std::string& dataset) {
  return voxel::test::run_command(
             "cd " + quoted(dataset) +
             " && find . -type f -not -path './.tilestore/*' | LC_ALL=C sort | xargs sha256sum"
             " && for f in $(find ./.tilestore -type f | LC_ALL=C sort); do"
             " echo \"$(tail -c +4097 \"$f\" | sha256sum | cut -c1-64)  $f after its header\"; done")
      .second;
}

// A fresh server's first `fast` view of `dataset` reads every tile it needs from the texel store
// the ingest wrote: the store's key is the committed manifest's (no rebuild) and no tile is packed
// from its PNGs.
inline void expect_store_current(const std::string& dataset) {
  auto t = voxel::open_dataset(dataset, std::make_shared<voxel::TileCache>());
  const voxel::TerrainInfo& info = t->info();
  voxel::Camera c{.x = info.width / 2.0,
                  .y = info.height - 5.0,
                  .z = info.max_m / info.cell_size_m + 40,
                  .heading_deg = 0,
                  .pitch_deg = -30,
                  .width = 320,
                  .height = 180,
                  .distance = 300};
  voxel::render(*t, c, voxel::Scene{}, voxel::quality_preset("fast"));
  const auto texels = voxel::texel_store_stats(*t), tiles = voxel::tile_store_stats(*t);
  EXPECT_GT(texels.hits, 0u) << dataset;
  EXPECT_EQ(texels.fills, 0u) << dataset << ": a tile was packed from its PNGs";
  EXPECT_EQ(texels.rebuilds + texels.repairs, 0u) << dataset << ": the ingest's store was not taken as current";
  EXPECT_EQ(tiles.hits + tiles.fills, 0u) << dataset << ": a tile was decoded";
}

// Writes `out`, a DEM with nodata: Olinda's heights with an enclosed hole (filled), a bay open to
// the west edge (left nodata) and a hole larger than the fill distance (its centre left nodata).
inline void write_dem_with_voids(const std::string& out) {
  const std::string src = shared_geotiff("olinda_dem_utm25s.tif");
  auto [rc, log] =
      voxel::test::run_command("gdal_translate -q -ot Float32 -a_nodata -9999 " + quoted(src) + " " + quoted(out));
  ASSERT_EQ(rc, 0) << log;
  GDALDatasetH ds = GDALOpen(out.c_str(), GA_Update);
  ASSERT_NE(ds, nullptr);
  GDALRasterBandH b = GDALGetRasterBand(ds, 1);
  const int w = GDALGetRasterXSize(ds), h = GDALGetRasterYSize(ds);
  std::vector<float> z(std::size_t(w) * h);
  EXPECT_EQ(GDALRasterIO(b, GF_Read, 0, 0, w, h, z.data(), w, h, GDT_Float32, 0, 0), CE_None);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const bool hole = (i - 60) * (i - 60) + (j - 30) * (j - 30) < 16;
      const bool bay = i < 25 && j > 50 && j < 62;
      const bool big = std::abs(i - 70) < 12 && std::abs(j - 80) < 12;
      if (hole || bay || big) z[std::size_t(j) * w + i] = -9999;
    }
  EXPECT_EQ(GDALRasterIO(b, GF_Write, 0, 0, w, h, z.data(), w, h, GDT_Float32, 0, 0), CE_None);
  GDALClose(ds);
}

// The options of both tests: the imagery is finer than the DEM, so the grid is a warp (351 x 351);
// tiles of 32 give 11 tile rows.
inline std::string voids_imagery_shadows_options() {
  return "--imagery " + quoted(shared_geotiff("olinda_L7_ETMs.tif")) +
         " --bands 3,2,1 --shadows --altitude 25 --tile 32 --fill-distance 6 -q";
}

}  // namespace ingest_test
