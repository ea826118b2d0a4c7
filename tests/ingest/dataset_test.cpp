// The dataset written by ingest: heights round-trip within the quantisation step, the manifest
// carries the contract keys, the pyramid halves down to one tile, level0.vrt opens in GDAL, voids
// are filled and counted.
#include <fstream>
#include <random>

#include "ingest_test_support.hpp"
#include "voxel/core/error.hpp"

namespace {

using namespace ingest_test;

class Dataset : public Scratch {};

void expect_round_trip(const std::string& src, const std::string& out, int bits) {
  voxel::IngestOptions o{.dem = src, .out = out, .bits = bits};
  auto r = voxel::ingest(o);
  DatasetReader ds(out);
  EXPECT_EQ(ds.m.bits, bits);
  EXPECT_LE(r.max_quantisation_error_m, ds.m.scale / 2 * (1 + 1e-9));
  auto truth = read_band(src);
  ASSERT_EQ(truth.w, ds.m.width);
  ASSERT_EQ(truth.h, ds.m.height);
  std::mt19937 rng(1234 + bits);
  std::uniform_int_distribution<int> ui(0, truth.w - 1), uj(0, truth.h - 1);
  double worst = 0;
  for (int k = 0; k < 2000; ++k) {
    const int i = ui(rng), j = uj(rng);
    worst = std::max(worst, std::abs(ds.metres(0, i, j) - truth.at(i, j)));
  }
  // scale/2 from rounding, plus float32 storage of the source heights (~1e-4 m at 1000 m).
  EXPECT_LE(worst, ds.m.scale / 2 + 1e-4) << bits << " bits, scale " << ds.m.scale;
  EXPECT_GT(worst, 0.0);  // the check is not vacuous: quantisation does err
}

TEST_F(Dataset, LongyearbyenHeightsRoundTripWithinHalfAStep16Bit) {
  const std::string src = shared_geotiff("longyearbyen_DEM_1995.tif");
  SKIP_WITHOUT_SHARED(src);
  expect_round_trip(src, path("lyb16"), 16);
}

TEST_F(Dataset, LongyearbyenHeightsRoundTripWithinHalfAStep8Bit) {
  const std::string src = shared_geotiff("longyearbyen_DEM_1995.tif");
  SKIP_WITHOUT_SHARED(src);
  expect_round_trip(src, path("lyb8"), 8);
}

TEST_F(Dataset, ManifestHasTheContractKeys) {
  const std::string src = shared_geotiff("longyearbyen_DEM_1995.tif");
  SKIP_WITHOUT_SHARED(src);
  voxel::IngestOptions o{.dem = src, .out = path("lyb")};
  voxel::ingest(o);
  std::ifstream in(path("lyb/manifest.json"));
  auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["format"], "voxel-dataset");
  EXPECT_EQ(j["version"], 1);
  EXPECT_EQ(j["width"], 1332);
  EXPECT_EQ(j["height"], 985);
  EXPECT_EQ(j["tile_size"], 256);
  EXPECT_EQ(j["levels"], 4);
  EXPECT_EQ(j["elevation"]["bits"], 16);
  EXPECT_NEAR(j["elevation"]["min_m"].get<double>(), 8.37611198425, 1e-6);
  EXPECT_NEAR(j["elevation"]["max_m"].get<double>(), 1022.29498291, 1e-5);
  EXPECT_EQ(j["elevation"]["voids_filled"], 0);
  EXPECT_EQ(j["cell_size_m"], nlohmann::json({20.0, 20.0}));
  EXPECT_EQ(j["crs"]["epsg"], 25833);
  EXPECT_EQ(j["geotransform"], nlohmann::json({502810.0, 20.0, 0.0, 8674030.0, 0.0, -20.0}));
  EXPECT_EQ(j["hillshade"]["algorithm"], "horn");
  EXPECT_EQ(j["sources"][0]["sha256"], "57cb9059461e4f5aa31c594b029230cfa17c57b4a5b104a605b6416968255aab");
  EXPECT_EQ(j["georeferencing"]["method"], "kept");
  EXPECT_EQ(std::string(j["generator"]).rfind("voxel ", 0), 0u);
}

TEST_F(Dataset, PyramidHalvesDownToOneTileWithMeanHeightsAndAreaMeanColour) {
  // 300 x 200 at tile 64: levels 300, 150, 75, 38 wide -> 4 levels (38 x 25 fits one tile).
  const std::string dem = path("ramp.tif");
  write_dem(dem, 300, 200, {0, 10, 0, 0, 0, -10}, "EPSG:32633",
            [](int i, int j) { return 50 + 3 * std::sin(i * 0.1) * std::cos(j * 0.07) + 0.2 * i; });
  voxel::IngestOptions o{.dem = dem, .out = path("ds"), .tile = 64, .lod_height = voxel::LodHeight::mean};
  auto r = voxel::ingest(o);
  DatasetReader ds(o.out);
  ASSERT_EQ(ds.m.levels, 4);
  EXPECT_EQ(ds.m.extra["pyramid"]["height"], "mean");
  EXPECT_EQ(r.tiles, 5 * 4 + 3 * 2 + 2 * 1 + 1);
  const int lw[] = {300, 150, 75, 38}, lh[] = {200, 100, 50, 25};
  for (int k = 0; k < 4; ++k) {
    const int tx = (lw[k] - 1) / 64, ty = (lh[k] - 1) / 64;  // last (edge) tile holds only the rest
    auto hdr = voxel::read_png_header(voxel::tile_path(o.out, k, tx, ty, false));
    EXPECT_EQ(hdr.width, lw[k] - 64 * tx) << k;
    EXPECT_EQ(hdr.height, lh[k] - 64 * ty) << k;
  }
  // L1 (i, j) = mean of the 2 x 2 L0 samples (heights within one quantisation step).
  for (int j = 0; j < 100; j += 13)
    for (int i = 0; i < 150; i += 11) {
      const double mean = 0.25 * (ds.metres(0, 2 * i, 2 * j) + ds.metres(0, 2 * i + 1, 2 * j) +
                                  ds.metres(0, 2 * i, 2 * j + 1) + ds.metres(0, 2 * i + 1, 2 * j + 1));
      EXPECT_NEAR(ds.metres(1, i, j), mean, 1.01 * ds.m.scale) << i << "," << j;
    }
  auto c0 = voxel::read_png_rgb(voxel::tile_path(o.out, 0, 0, 0, true));
  auto c1 = voxel::read_png_rgb(voxel::tile_path(o.out, 1, 0, 0, true));
  for (int j = 0; j < 32; j += 5)
    for (int i = 0; i < 32; i += 5)
      for (int ch = 0; ch < 3; ++ch) {
        const double mean = 0.25 * (c0.pixel(2 * i, 2 * j)[ch] + c0.pixel(2 * i + 1, 2 * j)[ch] +
                                    c0.pixel(2 * i, 2 * j + 1)[ch] + c0.pixel(2 * i + 1, 2 * j + 1)[ch]);
        EXPECT_NEAR(c1.pixel(i, j)[ch], mean, 0.5 + 1e-9);
      }
}

TEST_F(Dataset, DefaultPyramidKeepsTheMaximumHeight) {
  const std::string dem = path("bumps.tif");
  write_dem(dem, 90, 70, {0, 10, 0, 0, 0, -10}, "EPSG:32633",
            [](int i, int j) { return 20 * std::sin(i * 0.7) * std::cos(j * 0.9) + ((i * 7 + j * 3) % 5); });
  voxel::IngestOptions o{.dem = dem, .out = path("ds"), .tile = 16};
  voxel::ingest(o);
  DatasetReader ds(o.out);
  EXPECT_EQ(ds.m.extra["pyramid"]["height"], "max");
  for (int k = 1; k < ds.m.levels; ++k) {
    const int w = (90 + (1 << k) - 1) >> k, h = (70 + (1 << k) - 1) >> k;
    const int pw = (90 + (1 << (k - 1)) - 1) >> (k - 1), ph = (70 + (1 << (k - 1)) - 1) >> (k - 1);
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i) {
        int mx = 0;
        for (int dj = 0; dj < 2; ++dj)
          for (int di = 0; di < 2; ++di)
            if (2 * i + di < pw && 2 * j + dj < ph) mx = std::max(mx, ds.code(k - 1, 2 * i + di, 2 * j + dj));
        ASSERT_EQ(ds.code(k, i, j), mx) << "level " << k << " at " << i << "," << j;  // rounding is monotonic
      }
  }
}

TEST_F(Dataset, Level0VrtOpensInGdalAndReadsMetres) {
  const std::string dem = path("hill.tif");
  write_dem(dem, 130, 70, {400000, 30, 0, 6000000, 0, -30}, "EPSG:32631",
            [](int i, int j) { return -40 + 0.7 * i + 0.3 * j; });
  voxel::IngestOptions o{.dem = dem, .out = path("ds"), .tile = 32};
  voxel::ingest(o);
  DatasetReader ds(o.out);
  GDALDatasetH vrt = GDALOpen(path("ds/level0.vrt").c_str(), GA_ReadOnly);
  ASSERT_NE(vrt, nullptr);
  EXPECT_EQ(GDALGetRasterXSize(vrt), 130);
  EXPECT_EQ(GDALGetRasterYSize(vrt), 70);
  double gt[6];
  ASSERT_EQ(GDALGetGeoTransform(vrt, gt), CE_None);
  EXPECT_EQ(gt[0], 400000);
  EXPECT_EQ(gt[5], -30);
  OGRSpatialReferenceH srs = GDALGetSpatialRef(vrt);
  ASSERT_NE(srs, nullptr);
  EXPECT_STREQ(OSRGetAuthorityCode(srs, nullptr), "32631");
  GDALRasterBandH b = GDALGetRasterBand(vrt, 1);
  const double scale = GDALGetRasterScale(b, nullptr), offset = GDALGetRasterOffset(b, nullptr);
  std::vector<double> v(130 * 70);
  ASSERT_EQ(GDALRasterIO(b, GF_Read, 0, 0, 130, 70, v.data(), 130, 70, GDT_Float64, 0, 0), CE_None);
  GDALClose(vrt);
  for (int j = 0; j < 70; j += 3)
    for (int i = 0; i < 130; i += 7) {
      const double metres = offset + scale * v[std::size_t(j) * 130 + i];
      EXPECT_NEAR(metres, -40 + 0.7 * i + 0.3 * j, ds.m.scale / 2 + 1e-4);
    }
  auto color = read_band(path("ds/level0_color.vrt"), 2);
  auto tiles = ds.color0(1);
  EXPECT_EQ(color.v, tiles.v);
}

TEST_F(Dataset, NodataAndNanVoidsAreFilledAndCounted) {
  // A tilted plane with a 5 x 5 nodata hole and 3 NaN samples.
  const std::string dem = path("holes.tif");
  write_dem(
      dem, 60, 40, {0, 10, 0, 0, 0, -10}, "EPSG:32633",
      [](int i, int j) {
        if (i >= 20 && i < 25 && j >= 10 && j < 15) return -9999.0;
        if (j == 30 && (i == 5 || i == 40 || i == 59)) return std::nan("");
        return 100.0 + i + 0.5 * j;
      },
      -9999.0);
  voxel::IngestOptions o{.dem = dem, .out = path("ds")};
  auto r = voxel::ingest(o);
  // 25 + 2 enclosed voids; the NaN in the last column touches the edge: outside, kept nodata.
  EXPECT_EQ(r.voids_filled, 27);
  DatasetReader ds(o.out);
  EXPECT_EQ(ds.m.voids_filled, 27);
  EXPECT_EQ(ds.code(0, 59, 30), 0);
  EXPECT_GE(ds.m.min_m, 100.0 - 1e-9);  // -9999 is not a height
  for (int j = 10; j < 15; ++j)
    for (int i = 20; i < 25; ++i) EXPECT_NEAR(ds.metres(0, i, j), 100.0 + i + 0.5 * j, 2.0) << i << "," << j;
  EXPECT_NEAR(ds.metres(0, 40, 30), 100.0 + 40 + 15, 1.0);
}

TEST_F(Dataset, NegativeElevationsAndIntegerDems) {
  const std::string dem = path("below_sea.tif");
  write_dem(
      dem, 50, 50, {0, 10, 0, 0, 0, -10}, "EPSG:32636", [](int i, int j) { return -430 + 3 * i + 2 * j; }, std::nullopt,
      GDT_Int16);
  voxel::IngestOptions o{.dem = dem, .out = path("ds")};
  auto r = voxel::ingest(o);
  EXPECT_DOUBLE_EQ(r.min_m, -430);
  EXPECT_DOUBLE_EQ(r.max_m, -430 + 3 * 49 + 2 * 49);
  DatasetReader ds(o.out);
  EXPECT_NEAR(ds.metres(0, 0, 0), -430, 1e-9);
  EXPECT_NEAR(ds.metres(0, 49, 49), -185, 1e-9);
  EXPECT_NEAR(ds.metres(0, 17, 3), -430 + 51 + 6, ds.m.scale / 2 + 1e-9);
}

TEST_F(Dataset, UngeoreferencedDemWithExplicitCellSizeIsALocalGrid) {
  const std::string dem = path("plain.tif");
  write_dem(dem, 30, 20, {}, "", [](int i, int j) { return i * j; });
  voxel::IngestOptions o{.dem = dem, .out = path("ds"), .cell_size = 2.5};
  voxel::ingest(o);
  DatasetReader ds(o.out);
  EXPECT_EQ(ds.m.cell_size_m[0], 2.5);
  EXPECT_FALSE(ds.m.extra.contains("crs"));
  EXPECT_EQ(ds.m.extra["georeferencing"]["method"], "local");
  EXPECT_NEAR(ds.metres(0, 29, 19), 29 * 19, ds.m.scale / 2 + 1e-9);
}

TEST_F(Dataset, MissingParentFoldersAreCreated) {
  const std::string dem = path("a.tif");
  write_dem(dem, 20, 20, {0, 10, 0, 0, 0, -10}, "EPSG:32633", [](int i, int) { return i; });
  voxel::IngestOptions o{.dem = dem, .out = path("out/datasets/a")};
  voxel::ingest(o);
  EXPECT_EQ(DatasetReader(o.out).m.width, 20);
}

TEST_F(Dataset, ForceReplacesAnExistingDataset) {
  const std::string dem = path("a.tif");
  write_dem(dem, 20, 20, {0, 10, 0, 0, 0, -10}, "EPSG:32633", [](int i, int) { return i; });
  voxel::IngestOptions o{.dem = dem, .out = path("ds")};
  voxel::ingest(o);
  write_dem(dem, 24, 20, {0, 10, 0, 0, 0, -10}, "EPSG:32633", [](int i, int) { return 2 * i; });
  EXPECT_THROW(voxel::ingest(o), voxel::Error);
  EXPECT_EQ(DatasetReader(o.out).m.width, 20);  // untouched
  o.force = true;
  voxel::ingest(o);
  EXPECT_EQ(DatasetReader(o.out).m.width, 24);
}

}  // namespace

#include <gdal_utils.h>

namespace {

using namespace ingest_test;

class Mosaic : public Scratch {};

TEST_F(Mosaic, VrtMosaicOfTwoTilesIngestsLikeTheWholeDem) {
  auto height = [](int i, int j) { return 200 + 0.5 * i - 0.25 * j + 10 * std::sin(0.2 * i); };
  write_dem(path("west.tif"), 50, 40, {500000, 10, 0, 7000000, 0, -10}, "EPSG:32633", height);
  write_dem(path("east.tif"), 30, 40, {500500, 10, 0, 7000000, 0, -10}, "EPSG:32633",
            [&](int i, int j) { return height(i + 50, j); });
  const char* inputs[] = {nullptr, nullptr};
  const std::string west = path("west.tif"), east = path("east.tif");
  inputs[0] = west.c_str();
  inputs[1] = east.c_str();
  int usage_error = 0;
  GDALDatasetH vrt = GDALBuildVRT(path("mosaic.vrt").c_str(), 2, nullptr, inputs, nullptr, &usage_error);
  ASSERT_NE(vrt, nullptr);
  GDALClose(vrt);
  voxel::IngestOptions o{.dem = path("mosaic.vrt"), .out = path("ds")};
  auto r = voxel::ingest(o);
  EXPECT_EQ(r.width, 80);
  EXPECT_EQ(r.voids_filled, 0);
  DatasetReader ds(o.out);
  for (int j = 0; j < 40; j += 3)
    for (int i = 0; i < 80; i += 3) EXPECT_NEAR(ds.metres(0, i, j), height(i, j), ds.m.scale / 2 + 1e-4) << i;
}

TEST_F(Mosaic, OlindaDemPairsWithImageryInAnEquivalentButDifferentlyWrittenCrs) {
  // The DEM's CRS is a home-made "UTM Zone 25, Southern Hemisphere" (no EPSG code), the image's
  // EPSG:31985: the same projection, so the imagery must be placed, not refused.
  const std::string dem = shared_geotiff("olinda_dem_utm25s.tif"), img = shared_geotiff("olinda_L7_ETMs.tif");
  SKIP_WITHOUT_SHARED(dem);
  voxel::IngestOptions o{.dem = dem, .imagery = {img}, .out = path("ds"), .grid_from = voxel::GridFrom::dem};
  auto r = voxel::ingest(o);
  EXPECT_EQ(r.width, 111);  // the DEM's grid, as --resolution dem asks (the default is the imagery's)
  DatasetReader ds(o.out);
  EXPECT_EQ(ds.m.extra["georeferencing"]["method"], "kept");
  EXPECT_EQ(ds.m.extra["color"], "imagery x shade / 255");
  EXPECT_NEAR(ds.metres(0, 0, 0), read_band(dem).at(0, 0), ds.m.scale / 2 + 1e-4);
}

}  // namespace
