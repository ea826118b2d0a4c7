#pragma once
// Shared by the partitioned-ingest tests (partition_test, slurm_partition_test): the DEM with
// voids they ingest, and the dataset compare (sha256 of every file).
#include <cmath>
#include <string>
#include <vector>

#include "ingest_test_support.hpp"
#include "support/run_command.hpp"

namespace ingest_test {

inline std::string quoted(const std::string& p) { return "'" + p + "'"; }

// The sha256 of every file of a dataset, by relative path (one line each, sorted). The texel
// store (.tilestore/, a cache whose headers name the manifest's inode and mtime) is not the
// dataset: a one-process ingest writes it, a partitioned one leaves it to the server.
inline std::string file_hashes(const std::string& dataset) {
  return voxel::test::run_command("cd " + quoted(dataset) +
                                  " && find . -type f -not -path './.tilestore/*' | LC_ALL=C sort | xargs sha256sum")
      .second;
}

// Writes `out`, a DEM with nodata: Olinda's heights with an enclosed hole (filled), a bay open to
// the west edge (left nodata) and a hole larger than the fill distance (its centre left nodata).
inline void write_dem_with_voids(const std::string& out) {
  const std::string src = shared_geotiff("olinda_dem_utm25s.tif");
  auto [rc, log] = voxel::test::run_command("gdal_translate -q -ot Float32 -a_nodata -9999 " + quoted(src) + " " +
                                            quoted(out));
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
