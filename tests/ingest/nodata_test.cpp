// Nodata is kept (issue 10): only voids within --fill-distance samples of valid data are filled,
// the rest keep elevation.nodata_code; hillshade and the pyramid never read nodata as height.
#include <cmath>
#include <fstream>
#include <limits>

#include "ingest_test_support.hpp"

namespace {

using namespace ingest_test;

class Nodata : public Scratch {};

constexpr double kNoData = -9999;

// Plane 100 + i + 0.5 j with a 60 x 40 void block and a 4 x 4 hole.
bool void_at(int i, int j) { return (i >= 30 && i < 90 && j >= 20 && j < 60) || (i >= 8 && i < 12 && j >= 5 && j < 9); }
double plane(int i, int j) { return 100.0 + i + 0.5 * j; }

std::string holes_dem(const std::string& path) {
  write_dem(
      path, 120, 80, {500000, 10, 0, 7000000, 0, -10}, "EPSG:32633",
      [](int i, int j) { return void_at(i, j) ? kNoData : plane(i, j); }, kNoData);
  return path;
}

// Brute force: the Euclidean distance from (i, j) to the nearest valid sample, in samples.
double nearest_valid(int i, int j, int w, int h, bool (*is_void)(int, int)) {
  double best = 1e300;
  for (int jj = 0; jj < h; ++jj)
    for (int ii = 0; ii < w; ++ii)
      if (!is_void(ii, jj)) best = std::min(best, std::hypot(ii - i, jj - j));
  return best;
}

TEST_F(Nodata, OnlyVoidsWithinTheFillDistanceAreFilled) {
  for (int n : {0, 5, 16}) {
    voxel::IngestOptions o{
        .dem = holes_dem(path("holes.tif")), .out = path("ds" + std::to_string(n)), .fill_distance = n};
    o.tile = 32;  // several strips, so the rolling window's halo is exercised
    auto r = voxel::ingest(o);
    DatasetReader ds(o.out);
    ASSERT_TRUE(ds.m.nodata_code.has_value()) << n;
    EXPECT_EQ(*ds.m.nodata_code, 0);
    std::int64_t expect_nodata = 0, voids = 0;
    for (int j = 0; j < 80; ++j)
      for (int i = 0; i < 120; ++i) {
        const int code = ds.code(0, i, j);
        if (!void_at(i, j)) {
          EXPECT_NE(code, 0) << i << "," << j;
          EXPECT_NEAR(ds.metres(0, i, j), plane(i, j), ds.m.scale / 2 + 1e-6);
          continue;
        }
        ++voids;
        const double d = nearest_valid(i, j, 120, 80, void_at);
        if (d > n) {
          ++expect_nodata;
          EXPECT_EQ(code, 0) << "n " << n << " at " << i << "," << j << " d " << d;
        } else {
          ASSERT_NE(code, 0) << "n " << n << " at " << i << "," << j << " d " << d;
          // A weighted mean of valid samples at most n away: within n x |gradient| of the plane.
          EXPECT_LE(std::abs(ds.metres(0, i, j) - plane(i, j)), n * std::hypot(1.0, 0.5) + ds.m.scale) << i << "," << j;
        }
      }
    EXPECT_EQ(r.nodata_samples, expect_nodata) << n;
    EXPECT_EQ(r.voids_filled, voids - expect_nodata) << n;
    EXPECT_EQ(ds.m.nodata_samples, expect_nodata);
    EXPECT_EQ(ds.m.voids_filled, voids - expect_nodata);
    const auto j = nlohmann::json::parse(std::ifstream(o.out + "/manifest.json"));
    EXPECT_EQ(j["elevation"]["nodata_code"], 0);
    EXPECT_EQ(j["elevation"]["nodata_as"], "void");
    // Valid heights keep their range: code 0 is below the minimum.
    EXPECT_NEAR(ds.m.offset + ds.m.scale, ds.m.min_m, 1e-9);
  }
}

TEST_F(Nodata, DemWithoutVoidsHasNoNodataCode) {
  const std::string dem = path("plane.tif");
  write_dem(dem, 40, 30, {500000, 10, 0, 7000000, 0, -10}, "EPSG:32633", plane);
  voxel::IngestOptions o{.dem = dem, .out = path("ds")};
  voxel::ingest(o);
  const auto j = nlohmann::json::parse(std::ifstream(o.out + "/manifest.json"));
  EXPECT_FALSE(j["elevation"].contains("nodata_code"));
  EXPECT_EQ(j["elevation"]["nodata_samples"], 0);
  EXPECT_NEAR(double(j["elevation"]["offset"]), plane(0, 0), 1e-9);  // unchanged contract: offset = min
}

TEST_F(Nodata, NodataAsSeaIsRecordedAndVrtReadsNodata) {
  voxel::IngestOptions o{.dem = holes_dem(path("holes.tif")), .out = path("ds"), .nodata_as = voxel::NodataAs::sea};
  voxel::ingest(o);
  DatasetReader ds(o.out);
  EXPECT_EQ(ds.m.nodata_as, "sea");
  // GDAL sees the nodata through level0.vrt.
  GDALDatasetH vrt = GDALOpen((o.out + "/level0.vrt").c_str(), GA_ReadOnly);
  ASSERT_NE(vrt, nullptr);
  int has = 0;
  EXPECT_EQ(GDALGetRasterNoDataValue(GDALGetRasterBand(vrt, 1), &has), 0.0);
  EXPECT_TRUE(has);
  GDALClose(vrt);
}

TEST_F(Nodata, HillshadeBesideNodataIsTheExactPlaneShade) {
  // A plane with nodata everywhere right of column 30, no filling: the samples beside the
  // nodata would shade wrongly if nodata were read as any height.
  const std::string dem = path("half.tif");
  write_dem(
      dem, 60, 40, {500000, 10, 0, 7000000, 0, -10}, "EPSG:32633",
      [](int i, int j) { return i >= 30 ? kNoData : 200.0 + 2.0 * i + 3.0 * j; }, kNoData);
  voxel::IngestOptions o{.dem = dem, .out = path("ds"), .color = voxel::ColorMode::shade, .fill_distance = 0};
  voxel::ingest(o);
  DatasetReader ds(o.out);
  const auto grey = ds.color0(0);
  // dz/dx east = 2/10, dz/dy north = -3/10 (rows go south).
  const double expect = plane_shade(0.2, -0.3, 315, 45);
  for (int j = 0; j < 40; ++j)
    for (int i = 0; i < 30; ++i) EXPECT_NEAR(grey.at(i, j), expect, 1.0) << i << "," << j;
  for (int j = 0; j < 40; ++j) EXPECT_EQ(grey.at(45, j), 0) << "nodata has no colour";
}

TEST_F(Nodata, ShadowsAreNotCastByNodata) {
  // Low ground, with nodata in a band to the sun's side: if nodata were a height (e.g. the
  // mean, or the code-0 floor) nothing would change; if it were read as the maximum it would
  // shadow. Here the valid ground is a flat 100 m and nodata must not occlude anything.
  const std::string dem = path("band.tif");
  write_dem(
      dem, 60, 60, {500000, 10, 0, 7000000, 0, -10}, "EPSG:32633",
      [](int i, int j) { return (i < 20 && j < 20) ? kNoData : (i > 50 ? 400.0 : 100.0); }, kNoData);
  voxel::IngestOptions o{
      .dem = dem, .out = path("ds"), .color = voxel::ColorMode::shade, .shadows = true, .fill_distance = 0};
  voxel::ingest(o);
  const auto grey = DatasetReader(o.out).color0(0);
  const double flat = plane_shade(0, 0, 315, 45);
  // Just south-east of the nodata corner (sun in the north-west): lit.
  for (int j = 21; j < 30; ++j)
    for (int i = 21; i < 30; ++i) EXPECT_NEAR(grey.at(i, j), flat, 1.0) << i << "," << j;
}

TEST_F(Nodata, CoarseSampleIsNodataOnlyWhenAllChildrenAre) {
  // Level 0: 2 x 2 blocks with 0..4 valid children, heights and colours known per child.
  const std::string dem = path("blocks.tif");
  auto valid = [](int i, int j) {
    const int block = (i / 2 + 3 * (j / 2)) % 5;  // how many children of this block are valid
    const int child = (i % 2) + 2 * (j % 2);
    return child < block;
  };
  write_dem(
      dem, 40, 40, {500000, 10, 0, 7000000, 0, -10}, "EPSG:32633",
      [&](int i, int j) { return valid(i, j) ? 100.0 + 7 * i + 3 * j : kNoData; }, kNoData);
  voxel::IngestOptions o{
      .dem = dem, .out = path("ds"), .tile = 16, .color = voxel::ColorMode::tint, .fill_distance = 0};
  voxel::ingest(o);
  DatasetReader ds(o.out);
  const auto red0 = ds.color0(0);
  auto red1 = voxel::read_png_rgb(voxel::tile_path(o.out, 1, 0, 0, true));
  int all_void = 0, partly = 0;
  for (int J = 0; J < 16; ++J)
    for (int I = 0; I < 16; ++I) {
      double mx = -1e300, sum = 0;
      int n = 0;
      for (int j = 2 * J; j < 2 * J + 2; ++j)
        for (int i = 2 * I; i < 2 * I + 2; ++i)
          if (valid(i, j)) {
            mx = std::max(mx, ds.metres(0, i, j));
            sum += red0.at(i, j);
            ++n;
          }
      const int code = ds.code(1, I, J);
      if (n == 0) {
        EXPECT_EQ(code, 0) << I << "," << J;
        ++all_void;
      } else {
        ASSERT_NE(code, 0) << I << "," << J;
        EXPECT_NEAR(ds.metres(1, I, J), mx, ds.m.scale) << I << "," << J;  // max of the valid children
        EXPECT_NEAR(red1.pixel(I, J)[0], sum / n, 0.5 + 1e-9) << I << "," << J;
        if (n < 4) ++partly;
      }
    }
  EXPECT_GT(all_void, 10);
  EXPECT_GT(partly, 100);
}

TEST_F(Nodata, LuxembourgBorderStaysNodataBeyondTheFillDistance) {
  const std::string dem = shared_geotiff("luxembourg_elev.tif");
  SKIP_WITHOUT_SHARED(dem);
  voxel::IngestOptions o{.dem = dem, .out = path("ds"), .fill_distance = 2};
  auto r = voxel::ingest(o);
  DatasetReader ds(o.out);
  // 46 % of the source grid is outside the border; the warp adds its rotated edges.
  EXPECT_GE(r.voids_filled + r.nodata_samples, 3900);
  EXPECT_GT(r.nodata_samples, 2000);
  EXPECT_GE(r.min_m, 141 - 1e-3);  // fills interpolate between valid heights
  EXPECT_LE(r.max_m, 547 + 1e-3);
  std::int64_t zeros = 0;
  for (int j = 0; j < ds.m.height; ++j)
    for (int i = 0; i < ds.m.width; ++i) zeros += ds.code(0, i, j) == 0;
  EXPECT_EQ(zeros, r.nodata_samples);
}

}  // namespace
