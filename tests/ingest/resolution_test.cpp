// --resolution dem|imagery|METRES (issue 26): imagery finer than the DEM keeps its resolution on a
// finer dataset grid (up to 4x the DEM's samples per axis), heights cubic between the DEM's
// samples, and every derived quantity (cell size, hillshade, nodata, fill distance, pyramid) on
// that grid.
#include <algorithm>

#include "ingest_test_support.hpp"
#include "voxel/core/error.hpp"

namespace {

using namespace ingest_test;

constexpr double kX0 = 500000, kY0 = 5000000, kCell = 30;  // the DEM: 40 x 30 samples of 30 m
constexpr int kW = 40, kH = 30;

double hills(int i, int j) { return 100 + 20 * std::sin(0.3 * i) + 15 * std::cos(0.25 * j) + 0.05 * i * j; }

class Resolution : public Scratch {
 protected:
  std::string dem(const std::function<double(int, int)>& f = hills, std::optional<double> nodata = std::nullopt) {
    const std::string d = path("dem.tif");
    write_dem(d, kW, kH, {kX0, kCell, 0, kY0, 0, -kCell}, "EPSG:32633", f, nodata);
    return d;
  }
  // Imagery over the DEM's extent, `k` times finer per axis, white (so the colour is the shade).
  std::string imagery(int k, const std::string& name = "img.tif") {
    const std::string p = path(name);
    write_rgb(p, kW * k, kH * k, {kX0, kCell / k, 0, kY0, 0, -kCell / k}, "EPSG:32633",
              [](int, int) { return 0xffffffu; });
    return p;
  }
  voxel::IngestResult run(voxel::IngestOptions o, const std::string& out) {
    o.out = path(out);
    o.tile = 16;
    return voxel::ingest(o);
  }
};

TEST_F(Resolution, TwiceFinerImageryGivesTheImageryGridByDefault) {
  const auto r = run({.dem = dem(), .imagery = {imagery(2)}}, "fine");
  const DatasetReader ds(path("fine"));
  EXPECT_EQ(ds.m.width, 2 * kW);
  EXPECT_EQ(ds.m.height, 2 * kH);
  const auto gt = ds.m.extra["geotransform"].get<std::vector<double>>();
  ASSERT_EQ(gt.size(), 6u);
  EXPECT_NEAR(gt[0], kX0, 1e-6);
  EXPECT_NEAR(gt[1], kCell / 2, 1e-9);
  EXPECT_NEAR(gt[3], kY0, 1e-6);
  EXPECT_NEAR(gt[5], -kCell / 2, 1e-9);
  EXPECT_NEAR(ds.m.cell_size_m[0], kCell / 2, 1e-9);
  EXPECT_NEAR(ds.m.cell_size_m[1], kCell / 2, 1e-9);
  EXPECT_EQ(ds.m.extra["grid"]["resolution_source"], "imagery");
  EXPECT_EQ(ds.m.extra["grid"]["capped"], false);
  EXPECT_EQ(ds.m.extra["georeferencing"]["resampling"], "cubic");
  // The pyramid grows with the grid: one more level for twice the samples per axis.
  run({.dem = dem(), .imagery = {imagery(2)}, .grid_from = voxel::GridFrom::dem}, "coarse");
  EXPECT_EQ(ds.m.levels, DatasetReader(path("coarse")).m.levels + 1);
  EXPECT_TRUE(r.warnings.empty());
}

TEST_F(Resolution, DemKeepsTheDemGridAndItsHeights) {
  run({.dem = dem(), .imagery = {imagery(2)}, .grid_from = voxel::GridFrom::dem}, "dem");
  run({.dem = dem()}, "plain");  // DEM alone: the grid it always had
  const DatasetReader ds(path("dem")), plain(path("plain"));
  EXPECT_EQ(ds.m.width, kW);
  EXPECT_EQ(ds.m.height, kH);
  EXPECT_NEAR(ds.m.cell_size_m[0], kCell, 1e-9);
  EXPECT_EQ(ds.m.extra["grid"]["resolution_source"], "dem");
  EXPECT_EQ(ds.m.extra["georeferencing"]["method"], "kept");
  EXPECT_EQ(ds.heights0().v, plain.heights0().v);
  EXPECT_FALSE(plain.m.extra.contains("grid"));  // a DEM-only manifest is as before
}

TEST_F(Resolution, TenTimesFinerImageryIsCappedAtFourWithANotice) {
  const auto r = run({.dem = dem(), .imagery = {imagery(10)}}, "capped");
  const DatasetReader ds(path("capped"));
  EXPECT_EQ(ds.m.width, 4 * kW);
  EXPECT_EQ(ds.m.height, 4 * kH);
  EXPECT_NEAR(ds.m.cell_size_m[0], kCell / 4, 1e-9);
  EXPECT_EQ(ds.m.extra["grid"]["capped"], true);
  EXPECT_NEAR(ds.m.extra["grid"]["imagery_cell"][0].get<double>(), kCell / 10, 1e-9);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("capped"), std::string::npos) << r.warnings[0];
  EXPECT_NE(r.warnings[0].find("--resolution"), std::string::npos) << r.warnings[0];
}

TEST_F(Resolution, ImageryNoFinerThanTheDemKeepsTheDemGrid) {
  const std::string coarse = path("coarse.tif");
  write_rgb(coarse, kW / 2, kH / 2, {kX0, 2 * kCell, 0, kY0, 0, -2 * kCell}, "EPSG:32633",
            [](int, int) { return 0x808080u; });
  run({.dem = dem(), .imagery = {coarse}}, "ds");
  const DatasetReader ds(path("ds"));
  EXPECT_EQ(ds.m.width, kW);
  EXPECT_EQ(ds.m.extra["grid"]["resolution_source"], "dem");
  EXPECT_EQ(ds.m.extra["georeferencing"]["method"], "kept");
}

TEST_F(Resolution, MetresSetsTheCellAndBadValuesNameTheFlag) {
  run({.dem = dem(), .resolution = 10.0}, "ten");
  const DatasetReader ds(path("ten"));
  EXPECT_EQ(ds.m.width, kW * 3);
  EXPECT_EQ(ds.m.height, kH * 3);
  EXPECT_NEAR(ds.m.cell_size_m[0], 10, 1e-9);
  EXPECT_EQ(ds.m.extra["grid"]["resolution_source"], "metres");
  for (double bad : std::vector<double>{0.0, -5.0, std::nan(""), HUGE_VAL, 1e-4 /* 1.2e11 samples */}) {
    try {
      run({.dem = dem(), .resolution = bad}, "bad");
      ADD_FAILURE() << "no error for " << bad;
    } catch (const voxel::Error& e) {
      EXPECT_EQ(e.subject(), "--resolution") << e.what();
    }
    EXPECT_FALSE(fs::exists(path("bad")));
  }
}

TEST_F(Resolution, HeightsAtTheDemSamplesMatchTheDem) {
  // 3x finer: grid sample (3i + 1, 3j + 1) has its centre on DEM sample (i, j)'s, where the cubic
  // kernel interpolates (weight 1 there, 0 at the neighbours): only the quantisation remains.
  run({.dem = dem(), .imagery = {imagery(3)}}, "fine");
  const DatasetReader ds(path("fine"));
  ASSERT_EQ(ds.m.width, 3 * kW);
  double worst = 0;
  for (int j = 0; j < kH; ++j)
    for (int i = 0; i < kW; ++i) worst = std::max(worst, std::abs(ds.metres(0, 3 * i + 1, 3 * j + 1) - hills(i, j)));
  // 1e-4: the float32 work raster and the warper's float arithmetic around heights of ~100 m.
  EXPECT_LE(worst, ds.m.scale / 2 + 1e-4) << "scale " << ds.m.scale;
  // Between the samples the cubic may overshoot the DEM's range, but only by a fraction of it.
  const auto z = ds.heights0();
  const auto [lo, hi] = std::minmax_element(z.v.begin(), z.v.end());
  double dem_lo = 1e9, dem_hi = -1e9;
  for (int j = 0; j < kH; ++j)
    for (int i = 0; i < kW; ++i) dem_lo = std::min(dem_lo, hills(i, j)), dem_hi = std::max(dem_hi, hills(i, j));
  EXPECT_GT(*lo, dem_lo - 0.1 * (dem_hi - dem_lo));
  EXPECT_LT(*hi, dem_hi + 0.1 * (dem_hi - dem_lo));
}

TEST_F(Resolution, HillshadeUsesTheFinerCell) {
  // A plane rising 0.5 m per metre east: its shade depends on the slope, so a hillshade computed
  // with the DEM's cell on the finer grid would see half the slope.
  run({.dem = dem([](int i, int) { return 0.5 * kCell * i; }), .imagery = {imagery(2)}}, "plane");
  const DatasetReader ds(path("plane"));
  ASSERT_EQ(ds.m.width, 2 * kW);
  const auto red = ds.color0(0);
  const double expect = plane_shade(0.5, 0, 315, 45);
  for (int j = 4; j < ds.m.height - 4; j += 5)
    for (int i = 4; i < ds.m.width - 4; i += 5) ASSERT_NEAR(red.at(i, j), expect, 1.5) << i << "," << j;
}

TEST_F(Resolution, NodataAndFillDistanceCountDemSamples) {
  // Columns 0-7 are nodata (open to the edge: never filled), and a 6 x 6 hole inside that valid
  // data encloses, 3 DEM samples from its rim at most: --fill-distance 4 fills it on either grid
  // only if the distance counts DEM samples (on the 2x grid the hole's centre is 6 samples away).
  auto f = [](int i, int j) {
    return i < 8 ? -9999.0 : (i >= 20 && i < 26 && j >= 12 && j < 18) ? -9999.0 : hills(i, j);
  };
  const auto fine = run({.dem = dem(f, -9999.0), .imagery = {imagery(2)}, .fill_distance = 4}, "fine");
  const auto coarse =
      run({.dem = dem(f, -9999.0), .imagery = {imagery(2)}, .grid_from = voxel::GridFrom::dem, .fill_distance = 4},
          "coarse");
  EXPECT_EQ(coarse.nodata_samples, 8 * kH);
  // The bay is twice as wide on the finer grid; the cubic may take or leave one column at its rim.
  EXPECT_NEAR(double(fine.nodata_samples), 4.0 * coarse.nodata_samples, 2.0 * 2 * kH);
  EXPECT_GE(fine.voids_filled, 4 * 36);  // the whole hole, at least as large as 4x its DEM samples
  EXPECT_EQ(DatasetReader(path("fine")).m.extra["fill"]["distance_grid_samples"], 8);
  const DatasetReader ds(path("fine"));
  for (int j = 0; j < ds.m.height; ++j) EXPECT_EQ(ds.code(0, 2, j), 0) << j;  // the bay stays open
}

}  // namespace
