// The fill rule (issue 26): only voids that valid data encloses are filled, up to
// --fill-distance samples from valid data, and the fill is smooth (Laplace), not streaked.
#include <cmath>
#include <cstdio>

#include <ogr_srs_api.h>

#include "ingest_test_support.hpp"

namespace {

using namespace ingest_test;

class FillRule : public Scratch {};

constexpr double kNoData = -9999;

// A smooth surface: a plane with a gentle wave, so second differences are small but not zero.
double surface(int i, int j) { return 300 + 2.0 * i - 1.5 * j + 20 * std::sin(i / 9.0) * std::cos(j / 11.0); }
double plane(int i, int j) { return 300 + 2.0 * i - 1.5 * j; }
// A round hole (radius 7 at 30, 35), an L-shaped hole, and a bay open to the east edge.
bool in_hole(int i, int j) { return std::hypot(i - 30, j - 35) <= 7; }
bool in_l(int i, int j) { return (i >= 55 && i < 60 && j >= 10 && j < 30) || (i >= 55 && i < 75 && j >= 25 && j < 30); }
bool in_bay(int i, int j) { return i >= 80 && j >= 45 && j < 60; }
bool is_void(int i, int j) { return in_hole(i, j) || in_l(i, j) || in_bay(i, j); }

std::string holes_dem(const std::string& path, double (*f)(int, int)) {
  write_dem(
      path, 100, 70, {500000, 10, 0, 7000000, 0, -10}, "EPSG:32633",
      [f](int i, int j) { return is_void(i, j) ? kNoData : f(i, j); }, kNoData);
  return path;
}

TEST_F(FillRule, EnclosedHolesAreFilledAndABayOpenToTheEdgeIsNot) {
  voxel::IngestOptions o;
  o.dem = holes_dem(path("holes.tif"), plane);
  o.out = path("ds");
  o.tile = 32;  // several strips: the holes cross strip boundaries
  const auto r = voxel::ingest(o);
  DatasetReader ds(o.out);
  std::int64_t hole = 0, bay = 0;
  double worst = 0;
  for (int j = 0; j < 70; ++j)
    for (int i = 0; i < 100; ++i) {
      if (in_bay(i, j)) {
        ++bay;
        EXPECT_EQ(ds.code(0, i, j), 0) << "bay filled at " << i << "," << j;
      } else if (in_hole(i, j) || in_l(i, j)) {
        ++hole;
        ASSERT_NE(ds.code(0, i, j), 0) << "hole left open at " << i << "," << j;
        worst = std::max(worst, std::abs(ds.metres(0, i, j) - plane(i, j)));
      }
    }
  EXPECT_EQ(r.voids_filled, hole);
  EXPECT_EQ(r.nodata_samples, bay);
  // Laplace reproduces a plane: the error is the solver's tolerance plus the quantisation.
  EXPECT_LE(worst, 0.05 + ds.m.scale) << "worst error against the plane " << worst;
  EXPECT_EQ(ds.m.extra["fill"]["rule"], "enclosed voids within fill_distance");
}

TEST_F(FillRule, FilledHeightsAreAsSmoothAsTheTerrainAroundThem) {
  // Streaks (a fill from a few rays) are jumps of the second difference along lines inside the
  // filled area; a harmonic fill's second differences there stay of the order of the surface's.
  voxel::IngestOptions o;
  o.dem = holes_dem(path("wave.tif"), surface);
  o.out = path("ds");
  voxel::ingest(o);
  DatasetReader ds(o.out);
  const auto z = ds.heights0();
  auto second = [&](int i, int j, int di, int dj) {
    return std::abs(z.at(i - di, j - dj) + z.at(i + di, j + dj) - 2 * z.at(i, j));
  };
  double surface_worst = 0, fill_worst = 0;
  for (int j = 1; j < 69; ++j)
    for (int i = 1; i < 99; ++i) {
      if (in_bay(i, j)) continue;
      for (auto [di, dj] : {std::pair{1, 0}, {0, 1}, {1, 1}, {1, -1}}) {
        const int voids = is_void(i, j) + is_void(i - di, j - dj) + is_void(i + di, j + dj);
        if (in_bay(i - di, j - dj) || in_bay(i + di, j + dj)) continue;
        // The rim (valid and filled samples mixed) has a kink where the harmonic fill meets a
        // surface that is not harmonic; inside the fill there must be no jumps.
        if (voids != 0 && voids != 3) continue;
        double& worst = voids == 3 ? fill_worst : surface_worst;
        worst = std::max(worst, second(i, j, di, dj));
      }
    }
  EXPECT_GT(surface_worst, 0.05);  // the wave is there
  EXPECT_LE(fill_worst, 2 * surface_worst + 2 * ds.m.scale)
      << "fill " << fill_worst << " against the surface's own " << surface_worst;
}

TEST_F(FillRule, FillDistanceZeroFillsNothingAndTheDistanceLimitsTheFill) {
  for (int n : {0, 3}) {
    voxel::IngestOptions o;
    o.dem = holes_dem(path("holes.tif"), plane);
    o.out = path("ds" + std::to_string(n));
    o.fill_distance = n;
    const auto r = voxel::ingest(o);
    DatasetReader ds(o.out);
    for (int j = 0; j < 70; ++j)
      for (int i = 0; i < 100; ++i) {
        if (!is_void(i, j)) continue;
        // The hole's centre is 7 samples from its rim: beyond 3.
        double d = 1e9;
        for (int jj = 0; jj < 70; ++jj)
          for (int ii = 0; ii < 100; ++ii) {
            if (!is_void(ii, jj)) d = std::min(d, std::hypot(ii - i, jj - j));
          }
        const bool filled = ds.code(0, i, j) != 0;
        EXPECT_EQ(filled, !in_bay(i, j) && d <= n) << "n " << n << " at " << i << "," << j << " d " << d;
      }
    if (n == 0) {
      EXPECT_EQ(r.voids_filled, 0);
    }
  }
}

// Luxembourg: the country's outside (46 % of the grid) is nodata touching the raster's edge.
struct Lux {
  GdalGrid z;  // source heights, kNoData outside
  std::array<double, 6> gt{};
};

Lux read_lux(const std::string& path) {
  Lux l;
  l.z = read_band(path);
  GDALDatasetH ds = GDALOpen(path.c_str(), GA_ReadOnly);
  GDALGetGeoTransform(ds, l.gt.data());
  int has = 0;
  const double nd = GDALGetRasterNoDataValue(GDALGetRasterBand(ds, 1), &has);
  GDALClose(ds);
  for (auto& v : l.z.v)
    if (has && v == nd) v = kNoData;
  return l;
}

// For each level-0 sample, the source pixel under its centre (-1 outside the source grid).
std::vector<std::pair<int, int>> source_pixels(const DatasetReader& ds, const Lux& l) {
  OGRSpatialReferenceH dst = OSRNewSpatialReference(ds.m.extra["crs"]["wkt"].get<std::string>().c_str());
  OGRSpatialReferenceH geo = OSRNewSpatialReference(nullptr);
  OSRImportFromEPSG(geo, 4326);
  OSRSetAxisMappingStrategy(geo, OAMS_TRADITIONAL_GIS_ORDER);
  OSRSetAxisMappingStrategy(dst, OAMS_TRADITIONAL_GIS_ORDER);
  OGRCoordinateTransformationH t = OCTNewCoordinateTransformation(dst, geo);
  const auto gt = ds.m.extra["geotransform"].get<std::vector<double>>();
  std::vector<std::pair<int, int>> out;
  for (int j = 0; j < ds.m.height; ++j)
    for (int i = 0; i < ds.m.width; ++i) {
      double x = gt[0] + (i + 0.5) * gt[1], y = gt[3] + (j + 0.5) * gt[5];
      OCTTransform(t, 1, &x, &y, nullptr);
      const int c = int(std::floor((x - l.gt[0]) / l.gt[1])), r = int(std::floor((y - l.gt[3]) / l.gt[5]));
      out.push_back(c >= 0 && r >= 0 && c < l.z.w && r < l.z.h ? std::pair{c, r} : std::pair{-1, -1});
    }
  OCTDestroyCoordinateTransformation(t);
  OSRDestroySpatialReference(dst);
  OSRDestroySpatialReference(geo);
  return out;
}

// True when the source pixel (c, r) and its 8 neighbours are all nodata: well outside the data.
bool all_void_around(const Lux& l, int c, int r) {
  if (c < 0) return true;
  for (int dr = -1; dr <= 1; ++dr)
    for (int dc = -1; dc <= 1; ++dc) {
      const int cc = c + dc, rr = r + dr;
      if (cc >= 0 && rr >= 0 && cc < l.z.w && rr < l.z.h && l.z.at(cc, rr) != kNoData) return false;
    }
  return true;
}

TEST_F(FillRule, LuxembourgIsNeverFilledOutsideItsBorderWhileAHoleInsideIsAndABayIsNot) {
  const std::string src = shared_geotiff("luxembourg_elev.tif");
  SKIP_WITHOUT_SHARED(src);
  Lux l = read_lux(src);
  // A hole of radius 3 pixels inside the country, and a bay 3 rows wide cut from inside to the
  // outside; both must lie in valid data first.
  const int hc = 47, hr = 45;
  auto hole = [&](int c, int r) { return std::hypot(c - hc, r - hr) <= 3; };
  auto bay = [&](int c, int r) { return r >= 30 && r < 33 && c >= 40; };
  for (int r = 0; r < l.z.h; ++r)
    for (int c = 0; c < l.z.w; ++c)
      if (std::hypot(c - hc, r - hr) <= 5) {
        ASSERT_NE(l.z.at(c, r), kNoData) << "the hole must be inside the data";
      }
  ASSERT_NE(l.z.at(45, 31), kNoData) << "the bay must cut into the data";
  Lux cut = l;
  for (int r = 0; r < l.z.h; ++r)
    for (int c = 0; c < l.z.w; ++c)
      if (hole(c, r) || bay(c, r)) cut.z.v[std::size_t(r) * l.z.w + c] = kNoData;
  const std::string dem = path("lux_cut.tif");
  write_dem(
      dem, l.z.w, l.z.h, l.gt, "EPSG:4326", [&](int c, int r) { return cut.z.at(c, r); }, kNoData);

  for (int n : {16, 1000}) {  // the default, and a distance that reaches every void
    voxel::IngestOptions o;
    o.dem = dem;
    o.out = path("ds" + std::to_string(n));
    o.fill_distance = n;
    const auto r = voxel::ingest(o);
    DatasetReader ds(o.out);
    const auto px = source_pixels(ds, cut);
    std::int64_t outside = 0, filled_outside = 0, hole_checked = 0, bay_checked = 0;
    for (int j = 0; j < ds.m.height; ++j)
      for (int i = 0; i < ds.m.width; ++i) {
        const auto [c, rr] = px[std::size_t(j) * ds.m.width + i];
        const bool valid = ds.code(0, i, j) != 0;
        if (c >= 0 && std::hypot(c - hc, rr - hr) <= 1.5) {
          ++hole_checked;
          EXPECT_TRUE(valid) << "n " << n << ": the hole is open at " << i << "," << j;
          EXPECT_GE(ds.metres(0, i, j), 141 - 1e-3);
          EXPECT_LE(ds.metres(0, i, j), 547 + 1e-3);
          continue;
        }
        if (!all_void_around(cut, c, rr)) continue;
        ++outside;
        filled_outside += valid;
        if (c >= 0 && rr == 31 && c >= 50 && l.z.at(c, rr) != kNoData) {
          ++bay_checked;
          EXPECT_FALSE(valid) << "n " << n << ": the bay is filled at " << i << "," << j;
        }
      }
    EXPECT_EQ(filled_outside, 0) << "n " << n << ": filled outside the border";
    EXPECT_GT(outside, 2000) << n;  // the outside is checked, not skipped
    EXPECT_GT(hole_checked, 3) << n;
    EXPECT_GT(bay_checked, 5) << n;
    EXPECT_GT(r.voids_filled, 0) << n;
  }
}

// The file as shipped, with the default --fill-distance 16 (the before/after of docs/ingest.md):
// no sample well outside the border (its source pixel and their 8 neighbours nodata) is filled.
// The distance-only rule this replaced filled every void within 16 samples of valid data; the
// count of those well outside the border is printed beside the new count; it must be large, so
// that the check above is one the old rule fails.
TEST_F(FillRule, LuxembourgAsShippedFillsNothingOutsideItsBorder) {
  const std::string src = shared_geotiff("luxembourg_elev.tif");
  SKIP_WITHOUT_SHARED(src);
  const Lux l = read_lux(src);
  voxel::IngestOptions o;
  o.dem = src;
  o.out = path("ds");
  const auto r = voxel::ingest(o);
  DatasetReader ds(o.out);
  const auto px = source_pixels(ds, l);
  const int w = ds.m.width, h = ds.m.height;
  std::vector<bool> nodata(std::size_t(w) * h);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) nodata[std::size_t(j) * w + i] = ds.code(0, i, j) == 0;
  // The old rule's reach: a void whose nearest valid sample is at most 16 samples away (brute force).
  auto within_16 = [&](int i, int j) {
    for (int jj = std::max(0, j - 16); jj <= std::min(h - 1, j + 16); ++jj)
      for (int ii = std::max(0, i - 16); ii <= std::min(w - 1, i + 16); ++ii)
        if (!nodata[std::size_t(jj) * w + ii] && std::hypot(ii - i, jj - j) <= 16) return true;
    return false;
  };
  std::int64_t outside = 0, filled_outside = 0, old_rule_outside = 0, old_rule_all = 0;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      old_rule_all += nodata[std::size_t(j) * w + i] && within_16(i, j);
      const auto [c, rr] = px[std::size_t(j) * w + i];
      if (!all_void_around(l, c, rr)) continue;
      ++outside;
      const bool valid = !nodata[std::size_t(j) * w + i];
      filled_outside += valid;
      old_rule_outside += !valid && within_16(i, j);
    }
  std::printf(
      "luxembourg_elev.tif, grid %d x %d: %lld samples well outside the border, %lld filled; "
      "voids_filled %lld, nodata %lld; the distance-only rule would fill %lld of them (%lld voids in all)\n",
      w, h, static_cast<long long>(outside), static_cast<long long>(filled_outside),
      static_cast<long long>(r.voids_filled), static_cast<long long>(r.nodata_samples),
      static_cast<long long>(old_rule_outside), static_cast<long long>(old_rule_all));
  EXPECT_EQ(filled_outside, 0);
  EXPECT_EQ(r.voids_filled, 0) << "the shipped file has no enclosed void";
  EXPECT_GT(outside, 2000);
  EXPECT_GT(old_rule_outside, 1000);
}

}  // namespace
