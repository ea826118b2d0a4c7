// Hillshade at its extremes, through ingest and render: a vertical cliff (a 1000 m step between
// two neighbouring 10 m samples) and a perfectly flat DEM (min = max), for every algorithm.
#include <numbers>
#include "extremes_support.hpp"

using namespace voxel;
using namespace voxel::test;

namespace {

IngestOptions shade_ingest(const std::string& dem, const std::string& out, HillshadeAlgorithm a) {
  return IngestOptions{
      .dem = dem, .out = out, .hillshade = a, .azimuth = 315, .altitude = 45, .color = ColorMode::shade};
}

// Level-0 grey (channel 0) and metres of a one-tile dataset.
struct Level0 {
  TerrainInfo info;
  std::shared_ptr<const Tile> tile;
  int grey(int i, int j) const { return tile->color[std::size_t(j) * tile->w + i].r; }
  double metres(int i, int j) const { return info.offset + info.scale * tile->code[std::size_t(j) * tile->w + i]; }
};
Level0 level0(const std::shared_ptr<Terrain>& t) { return {t->info(), t->tile(0, 0, 0)}; }

}  // namespace

// Tolerances: the cliff's two shaded columns are the plane shade of Horn's 3x3 slope (50 m/m)
// within 1 grey level (rounding to a byte plus float heights); flat ground away from the cliff is
// round(1 + 254 sin 45) exactly; heights round-trip within half a 16-bit step; the rendered cliff
// stands where its samples are: the bilinear wall rises over x in [31.5, 32.5], 21 to 22 cells from
// the camera, so `reference` depths are within [20.9, 22.1] and the sweeps' within one 1-cell depth
// step more either way ([19.9, 23.1]; span blending interpolates depth from the ground before it).
TEST(ExtremesHillshade, VerticalCliffShadesFiniteAndRendersAsAWall) {
  TempDir dir;
  const int w = 64, h = 32;
  write_geotiff(dir / "cliff.tif", w, h, {500000, 10, 0, 8600000, 0, -10}, "EPSG:32633",
                [](int i, int) { return i < 32 ? 0.0 : 1000.0; });
  const auto t0 = std::chrono::steady_clock::now();
  IngestResult r = ingest(shade_ingest(dir / "cliff.tif", dir / "cliff", HillshadeAlgorithm::horn));
  EXPECT_EQ(r.width, w);
  auto terrain = open_dataset(dir / "cliff", std::make_shared<TileCache>());
  Level0 l0 = level0(terrain);
  // Horn's window straddling the step: ((0 + 0 + 0 + 0) - 4 * 1000) / (8 * 10) = 50 m/m rising east.
  const double cliff = plane_shade(50, 0, 315, 45), flat = std::round(1 + 254 * std::sin(std::numbers::pi / 4));
  for (int j = 1; j < h - 1; ++j) {
    EXPECT_NEAR(l0.grey(31, j), cliff, 1.0) << j;
    EXPECT_NEAR(l0.grey(32, j), cliff, 1.0) << j;
    for (int i : {1, 10, 29, 34, 50, 62}) EXPECT_EQ(l0.grey(i, j), flat) << i << "," << j;
    EXPECT_NEAR(l0.metres(31, j), 0, r.scale / 2 + 1e-9);
    EXPECT_NEAR(l0.metres(32, j), 1000, r.scale / 2 + 1e-9);
  }
  // A camera on the low ground 22 cells west of the step, 5 m up, looking east at the 100-cell wall.
  Camera c{.x = 10.5,
           .y = 16,
           .z = metres_to_cells(terrain->info(), 5),
           .heading_deg = 90,
           .width = 48,
           .height = 32,
           .distance = 200};
  for (const std::string q : {"fast", "balanced", "reference"}) {
    RenderOutput out = render(*terrain, c, flat_sky(), quality_preset(q), depth_too());
    expect_sane_depths(out, c.distance, q);
    for (int row = 0; row < c.height / 2; ++row) {  // every row above the horizon meets the wall
      ASSERT_FALSE(is_sky(out.image, c.width / 2, row)) << q << " row " << row;
      const double slack = q == "reference" ? 0.1 : 1.1;
      EXPECT_GE(out.depth.at(c.width / 2, row), 21.0 - slack) << q << " row " << row;
      EXPECT_LE(out.depth.at(c.width / 2, row), 22.0 + slack) << q << " row " << row;
    }
  }
  EXPECT_LT(seconds_since(t0), 20.0);
}

// Tolerances: every sample's shade is exactly round(1 + 254 sin 45) = 181 for every algorithm; the
// manifest's scale and range are finite with min = max = the DEM's height; rendered ground pixels
// are exactly that grey; the reference's ground depths (one sample per pixel, so the depth is
// the pixel centre's; with n x n samples a pixel reports its nearest sample) match the plane's
// analytic depth z_above / -slope within 1 %.
TEST(ExtremesHillshade, PerfectlyFlatDemIsOneGreyForEveryAlgorithm) {
  TempDir dir;
  const double height = 321.25;
  write_geotiff(dir / "flat.tif", 48, 48, {500000, 10, 0, 8600000, 0, -10}, "EPSG:32633",
                [height](int, int) { return height; });
  const double grey = std::round(1 + 254 * std::sin(std::numbers::pi / 4));
  for (HillshadeAlgorithm a :
       {HillshadeAlgorithm::horn, HillshadeAlgorithm::zevenbergen_thorne, HillshadeAlgorithm::multidirectional}) {
    const std::string out = dir / ("flat_" + std::to_string(int(a)));
    IngestResult r = ingest(shade_ingest(dir / "flat.tif", out, a));
    EXPECT_TRUE(std::isfinite(r.scale) && r.scale >= 0) << r.scale;
    EXPECT_DOUBLE_EQ(r.min_m, height);
    EXPECT_DOUBLE_EQ(r.max_m, height);
    auto terrain = open_dataset(out, std::make_shared<TileCache>());
    Level0 l0 = level0(terrain);
    for (int j = 0; j < 48; ++j)
      for (int i = 0; i < 48; ++i) {
        ASSERT_EQ(l0.grey(i, j), grey) << int(a) << " at " << i << "," << j;
        ASSERT_NEAR(l0.metres(i, j), height, 1e-6);
      }
    Camera c{.x = 24, .y = 44};
    const double above = 5;  // cells
    c.z = metres_to_cells(terrain->info(), height) + above;
    c.pitch_deg = -30;
    c.width = 32;
    c.height = 24;
    c.distance = 30;
    for (const std::string q : {"fast", "reference"}) {
      Quality quality = quality_preset(q);
      quality.supersample = 1;
      RenderOutput img = render(*terrain, c, flat_sky(), quality, depth_too());
      expect_sane_depths(img, c.distance, q);
      const View v(c);
      for (int row = 0; row < c.height; ++row) {
        const double s = v.slope_at(row + 0.5);
        if (s >= 0 || above / -s > 0.95 * c.distance) continue;  // sky, or too close to the cut
        const Rgb px = img.image.at(c.width / 2, row);
        ASSERT_EQ(int(px.r), grey) << q << " row " << row;
        if (q == "reference") {
          EXPECT_NEAR(img.depth.at(c.width / 2, row), above / -s, 0.01 * above / -s) << row;
        }
      }
    }
  }
}
