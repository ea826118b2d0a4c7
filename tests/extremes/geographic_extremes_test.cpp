// Geographic extremes through ingest, georeferencing and render: a DEM cap at 89.9 degrees north
// (warped to UPS North) and a DEM across the antimeridian (warped to one UTM zone).
#include "extremes_support.hpp"
#include "voxel/ingest/georef.hpp"

using namespace voxel;
using namespace voxel::test;

namespace {

// Heights of a dataset ingested from a DEM linear in latitude, at the centres of every third
// sample inside [lon0, lon1] x [lat0, lat1]: how many were checked and how many agree with
// base + slope (lat - lat_base) within `tolerance_m`.
struct Agreement {
  int checked = 0, good = 0;
};
Agreement heights_against_latitude(const std::string& dataset, double lon0, double lon1, double lat0, double lat1,
                                   double base, double slope, double lat_base, double tolerance_m) {
  const Manifest m = read_manifest(dataset);
  auto terrain = open_dataset(dataset, std::make_shared<TileCache>());
  auto geo = GeoRef::from_manifest(m);
  Agreement a;
  if (!geo) return a;
  for (int j = 0; j < m.height; j += 3)
    for (int i = 0; i < m.width; i += 3) {
      const auto ll = geo->cells_to_lonlat(i + 0.5, j + 0.5);
      EXPECT_TRUE(std::isfinite(ll[0]) && std::isfinite(ll[1])) << i << "," << j;
      if (ll[0] < lon0 || ll[0] > lon1 || ll[1] < lat0 || ll[1] > lat1) continue;
      const double z = terrain_height_cells(*terrain, i + 0.5, j + 0.5) * m.cell_size_m[0];
      EXPECT_TRUE(std::isfinite(z)) << i << "," << j;
      ++a.checked;
      a.good += std::abs(z - (base + slope * (ll[1] - lat_base))) <= tolerance_m;
    }
  return a;
}

// Renders from 2000 m above `lon, lat`, looking down: sane depths, ground at the bottom row.
void render_from_above(const std::string& dataset, double lon, double lat) {
  auto terrain = open_dataset(dataset, std::make_shared<TileCache>());
  auto geo = GeoRef::from_manifest(read_manifest(dataset));
  ASSERT_TRUE(geo.has_value());
  const auto p = geo->lonlat_to_cells(lon, lat);
  Camera c{.x = p[0],
           .y = p[1],
           .z = metres_to_cells(terrain->info(), 2000),
           .pitch_deg = -35,
           .width = 64,
           .height = 48,
           .distance = 200};
  for (const std::string q : {"fast", "balanced", "reference"}) {
    RenderOutput out = render(*terrain, c, flat_sky(), quality_preset(q), depth_too());
    expect_sane_depths(out, c.distance, q);
    EXPECT_FALSE(is_sky(out.image, 32, 47)) << q << ": the ground is below the camera";
  }
}

}  // namespace

// A DEM at 89.9N (10E..40E, 89.85N..89.95N: 6 km wide, 11 km tall) warped to UPS North, heights
// linear in latitude (500 m at 89.85N, 600 m at 89.95N). Tolerances: inside the wedge (a margin
// of one degree of longitude and 0.01 degree of latitude) every checked sample agrees with the
// analytic height within 1 m (bilinear warping of a field linear in latitude, plus half a 16-bit
// step); renders from above have sane depths; all under 30 s.
TEST(ExtremesGeographic, DemAt89Point9NorthIngestsAndRendersFinite) {
  TempDir dir;
  const auto t0 = std::chrono::steady_clock::now();
  write_geotiff(dir / "north.tif", 300, 20, {10, 0.1, 0, 89.95, 0, -0.005}, "EPSG:4326",
                [](int, int j) { return 500 + 1000 * (89.95 - (j + 0.5) * 0.005 - 89.85); });
  IngestOptions o{.dem = dir / "north.tif", .out = dir / "north", .resolution = 100};
  IngestResult r = ingest(o);
  EXPECT_EQ(read_manifest(o.out).extra["crs"]["epsg"].get<int>(), 32661) << "UPS North";
  EXPECT_TRUE(std::isfinite(r.min_m) && std::isfinite(r.max_m));
  const Agreement a = heights_against_latitude(o.out, 11, 39, 89.86, 89.94, 500, 1000, 89.85, 1.0);
  ASSERT_GT(a.checked, 50);
  EXPECT_EQ(a.good, a.checked);
  render_from_above(o.out, 25, 89.9);
  EXPECT_LT(seconds_since(t0), 30.0);
}

// The polar cap 89.8N..90N over every longitude, heights linear in latitude. Without
// -wo SAMPLE_GRID=YES GDAL's warper found no source pixels for the chunks around the pole and
// every sample above about 89.92N became a void filled flat (617.5 m). Tolerance: every checked
// sample between 89.82N and 89.99N within 2 m of 500 + 1000 (lat - 89.8) (bilinear warping of a
// field linear in latitude on a 0.005-degree grid, plus half a 16-bit step); renders from above
// the pole have sane depths.
TEST(ExtremesGeographic, PolarCapContainingThePoleKeepsItsHeights) {
  TempDir dir;
  write_geotiff(dir / "pole.tif", 360, 40, {-180, 1.0, 0, 90, 0, -0.005}, "EPSG:4326",
                [](int, int j) { return 500 + 1000 * (90 - (j + 0.5) * 0.005 - 89.8); });
  IngestOptions o{.dem = dir / "pole.tif", .out = dir / "pole", .resolution = 250};
  ingest(o);
  const Agreement a = heights_against_latitude(o.out, -180, 180, 89.82, 89.99, 500, 1000, 89.8, 2.0);
  ASSERT_GT(a.checked, 1000);
  EXPECT_EQ(a.good, a.checked);
  render_from_above(o.out, 0, 90);
}

// 179.7E..180.3E (longitudes written past 180), 16.5S..17S, heights linear in the unwrapped
// longitude. Tolerances: along a row of cells crossing lon 180 the exact surface rises
// monotonically with no step larger than twice the mean step (no seam); a low camera looking
// east across the antimeridian (fov 30, so the view stays inside the map sideways) sees no sky in
// any row whose ray would reach flat ground within 80 % of the draw distance (no gap in the grid).
TEST(ExtremesGeographic, AntimeridianIsSeamlessInTheRenderedDataset) {
  TempDir dir;
  write_geotiff(dir / "fiji.tif", 120, 100, {179.7, 0.005, 0, -16.5, 0, -0.005}, "EPSG:4326", [](int i, int j) {
    const double lon = 179.7 + (i + 0.5) * 0.005, lat = -16.5 - (j + 0.5) * 0.005;
    return 1000 + 2000 * (lon - 179.7) + 500 * (lat + 16.5);
  });
  IngestOptions o{.dem = dir / "fiji.tif", .out = dir / "fiji"};
  IngestResult r = ingest(o);
  EXPECT_LT(r.width, 200) << "one compact grid, not one spanning the globe";
  auto terrain = open_dataset(o.out, std::make_shared<TileCache>());
  auto geo = GeoRef::from_manifest(read_manifest(o.out));
  ASSERT_TRUE(geo.has_value());
  const auto west = geo->lonlat_to_cells(179.85, -16.75), east = geo->lonlat_to_cells(-179.85, -16.75);
  ASSERT_GT(east[0], west[0]) << "east of the antimeridian is further east in the grid";
  const int n = 60;
  std::vector<double> z(n + 1);
  for (int k = 0; k <= n; ++k) {
    const double t = double(k) / n;
    z[k] = terrain_height_cells(*terrain, west[0] + t * (east[0] - west[0]), west[1] + t * (east[1] - west[1]));
    ASSERT_TRUE(std::isfinite(z[k])) << k;
  }
  const double mean_step = (z[n] - z[0]) / n;
  ASSERT_GT(mean_step, 0);
  for (int k = 1; k <= n; ++k) {
    EXPECT_GT(z[k] - z[k - 1], -0.1 * mean_step) << k;
    EXPECT_LT(z[k] - z[k - 1], 2 * mean_step) << k;
  }
  Camera c{.x = west[0], .y = west[1]};
  c.z = terrain_height_cells(*terrain, c.x, c.y) + 3;
  c.heading_deg = 90 - geo->convergence_deg(179.85, -16.75);
  c.pitch_deg = -5;
  c.fov_deg = 30;
  c.width = 64;
  c.height = 48;
  c.distance = east[0] - west[0] + 10;
  const View view(c);
  for (const std::string q : {"fast", "reference"}) {
    RenderOutput out = render(*terrain, c, flat_sky(), quality_preset(q), depth_too());
    expect_sane_depths(out, c.distance, q);
    for (int row = 0; row < c.height; ++row) {
      const double s = view.slope_at(row + 0.5);
      if (s >= 0 || 3 / -s > 0.8 * c.distance) continue;
      for (int col = 0; col < c.width; ++col)
        ASSERT_FALSE(is_sky(out.image, col, row)) << q << " " << col << "," << row;
    }
  }
}
