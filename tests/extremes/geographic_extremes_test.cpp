// Geographic extremes through ingest, georeferencing and render: a DEM cap at 89.9 degrees north
// (warped to UPS North) and a DEM across the antimeridian (warped to one UTM zone).
#include "extremes_support.hpp"
#include "voxel/georef.hpp"

using namespace voxel;
using namespace voxel::test;

// The polar cap 89.8N..90N, every longitude, heights linear in latitude (500 m at 89.8N, 700 m at
// the pole). Tolerances: heights at sample centres between 89.82N and 89.99N agree with the
// analytic 500 + 1000 (lat - 89.8) within 2 m (bilinear warping of a field linear in latitude on
// a 0.005-degree grid, plus half a 16-bit step) for at least 95 % of them (the source's
// -180/180 edge is not interpolated across); every depth of renders from above the pole is sane;
// ingest and renders take under 30 s.
TEST(ExtremesGeographic, DemAt89Point9NorthIngestsAndRendersFinite) {
  TempDir dir;
  const auto t0 = std::chrono::steady_clock::now();
  write_geotiff(dir / "pole.tif", 360, 40, {-180, 1.0, 0, 90, 0, -0.005}, "EPSG:4326",
                [](int, int j) { return 500 + 1000 * (90 - (j + 0.5) * 0.005 - 89.8); });
  IngestOptions o;
  o.dem = dir / "pole.tif";
  o.out = dir / "pole";
  o.resolution = 250;  // metres; the cap is 44 km across
  IngestResult r = ingest(o);
  const Manifest m = read_manifest(o.out);
  ASSERT_TRUE(m.extra.contains("crs"));
  EXPECT_EQ(m.extra["crs"]["epsg"].get<int>(), 32661) << "UPS North";
  EXPECT_TRUE(std::isfinite(r.min_m) && std::isfinite(r.max_m));
  auto terrain = open_dataset(o.out, std::make_shared<TileCache>());
  auto geo = GeoRef::from_manifest(m);
  ASSERT_TRUE(geo.has_value());
  int checked = 0, good = 0;
  for (int j = 0; j < r.height; j += 3)
    for (int i = 0; i < r.width; i += 3) {
      const auto ll = geo->cells_to_lonlat(i + 0.5, j + 0.5);
      ASSERT_TRUE(std::isfinite(ll[0]) && std::isfinite(ll[1]));
      if (ll[1] < 89.82 || ll[1] > 89.99) continue;
      const double z = terrain_height_cells(*terrain, i + 0.5, j + 0.5) * m.cell_size_m[0];
      ASSERT_TRUE(std::isfinite(z)) << i << "," << j;
      ++checked;
      good += std::abs(z - (500 + 1000 * (ll[1] - 89.8))) <= 2.0;
    }
  ASSERT_GT(checked, 1000);
  EXPECT_GE(good, 0.95 * checked) << good << " of " << checked;
  // Above the pole, looking along the grid's north and down at the cap.
  const auto pole = geo->lonlat_to_cells(0, 90);
  Camera c;
  c.x = pole[0];
  c.y = pole[1];
  c.z = metres_to_cells(terrain->info(), 2000);
  c.pitch_deg = -35;
  c.width = 64;
  c.height = 48;
  c.distance = 200;
  for (const std::string q : {"fast", "balanced", "reference"}) {
    RenderOutput out = render(*terrain, c, flat_sky(), quality_preset(q), depth_too());
    expect_sane_depths(out, c.distance, q);
    EXPECT_FALSE(is_sky(out.image, 32, 47)) << q << ": the cap is below the camera";
  }
  EXPECT_LT(seconds_since(t0), 30.0);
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
  IngestOptions o;
  o.dem = dir / "fiji.tif";
  o.out = dir / "fiji";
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
  Camera c;
  c.x = west[0];
  c.y = west[1];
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
      for (int col = 0; col < c.width; ++col) ASSERT_FALSE(is_sky(out.image, col, row)) << q << " " << col << "," << row;
    }
  }
}
