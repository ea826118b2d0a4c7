// `reference` against an oracle outside the renderer (tests/support/ray_oracle.hpp: brute-force
// rays against its own bilinear surface, its own camera maths from the contract). First the
// oracle itself against closed forms (flat ground, a tilted plane, a cliff), then `reference`
// pixel by pixel against it on real and built terrain at 64 x 40, one sample per pixel.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "nodata_terrain.hpp"
#include "ray_oracle.hpp"
#include "temp_dir.hpp"
#include "test_terrain.hpp"
#include "voxel/ingest/georef.hpp"
#include "voxel/ingest/ingest.hpp"
#include "voxel/render/dataset.hpp"
#include "voxel/render/map_pair.hpp"
#include "voxel/render/png.hpp"
#include "voxel/render/render.hpp"

using namespace voxel;
using namespace voxel::test;

namespace {

constexpr Rgb kSkyFlat{10, 20, 250};

oracle::Cam small_cam(double x, double y, double z, double heading, double pitch, double distance) {
  return {x, y, z, heading, pitch, 60, 64, 40, 0.05, distance};
}

double ray_slope(const oracle::Cam& c, int r) {
  const double F = (c.width / 2.0) / std::tan(c.fov_deg * std::numbers::pi / 360);
  const double yh = c.height / 2.0 + F * std::tan(c.pitch_deg * std::numbers::pi / 180);
  return (yh - (r + 0.5)) / F;
}

oracle::Field field_of(int w, int h, const std::function<double(int, int)>& z, bool periodic) {
  oracle::Field f;
  f.width = w;
  f.height = h;
  f.periodic = periodic;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      f.z.push_back(z(i, j));
      f.rgb.push_back({double(40 + i % 100), double(60 + j % 120), double((i * 3 + j) % 200)});
    }
  return f;
}

// Every row's expected depth from a closed form (infinity: sky) against the oracle's.
void expect_depths(const oracle::Field& f, const oracle::Cam& c, const std::function<double(int col, int row)>& want) {
  const auto hits = oracle::trace(f, c);
  int terrain = 0;
  for (int r = 0; r < c.height; ++r)
    for (int col = 0; col < c.width; ++col) {
      const double w = want(col, r), got = hits[std::size_t(r) * c.width + col].d;
      if (std::isinf(w)) {
        EXPECT_TRUE(std::isinf(got)) << "col " << col << " row " << r << ": " << got;
      } else {
        ++terrain;
        EXPECT_NEAR(got, w, 1e-9 * w) << "col " << col << " row " << r;
      }
    }
  EXPECT_GT(terrain, c.width * 5) << "the closed form should see terrain";
}

}  // namespace

TEST(RayOracle, FlatGroundMeetsEachRayWhereTheClosedFormSays) {
  const auto f = field_of(
      64, 64, [](int, int) { return 10.0; }, true);
  const auto c = small_cam(20.3, 40.7, 50, 33, -20, 400);
  expect_depths(f, c, [&](int, int r) {
    const double s = ray_slope(c, r);
    const double d = s < 0 ? (10 - c.z) / s : INFINITY;
    return d >= c.near && d <= c.distance ? d : INFINITY;
  });
}

TEST(RayOracle, ATiltedPlaneMeetsEachRayWhereTheClosedFormSays) {
  // z = 5 + 0.3 x on a bounded map: bilinear interpolation reproduces a plane exactly, and the
  // view stays over the samples' centres (x, y in [0.5, 511.5]).
  const auto f = field_of(
      512, 512, [](int i, int) { return 5 + 0.3 * (i + 0.5); }, false);
  const auto c = small_cam(200, 256, 120, 90, -15, 150);  // looking east, up the slope
  expect_depths(f, c, [&](int, int r) {
    const double vx = 1, s = ray_slope(c, r);  // heading 90: f = (1, 0), r = (0, 1), so vx = 1
    const double d = (5 + 0.3 * c.x - c.z) / (s - 0.3 * vx);
    return d >= c.near && d <= c.distance ? d : INFINITY;
  });
}

TEST(RayOracle, ACliffMeetsEachRayOnTheFlatTheRampOrTheTop) {
  // Height 0 on rows < 100, 60 above: the bilinear surface ramps from y = 99.5 to 100.5.
  constexpr double kTop = 60, kFoot = 99.5;
  const auto f = field_of(
      256, 256, [](int, int j) { return j >= 100 ? kTop : 0.0; }, true);
  const auto c = small_cam(128, 60, 30, 180, -5, 120);  // looking south at the cliff
  expect_depths(f, c, [&](int, int r) {
    const double s = ray_slope(c, r), y0 = c.y;  // heading 180: f = (0, 1), y = y0 + d
    double best = INFINITY;
    auto take = [&](double d, double y_lo, double y_hi) {
      if (d >= c.near && d <= c.distance && y0 + d >= y_lo && y0 + d <= y_hi) best = std::min(best, d);
    };
    if (s < 0) take(-c.z / s, -1e9, kFoot);
    take((kTop * (y0 - kFoot) - c.z) / (s - kTop), kFoot, kFoot + 1);
    if (s > 0) take((kTop - c.z) / s, kFoot + 1, 1e9);
    return best;
  });
}

TEST(RayOracle, ANodataHoleShowsItsFarFaceWhereTheClosedFormSays) {
  // Flat ground at 10 with rows 60..89 of samples nodata: the cells with a nodata corner, no
  // surface, span y in [59.5, 90.5]. Looking north from y = 150 a ray that would meet the ground
  // there goes on and meets the hole's far edge (y = 59.5, d = 90.5) as a vertical face.
  auto f = field_of(
      64, 256, [](int, int) { return 10.0; }, true);
  f.valid.assign(f.z.size(), true);
  for (int j = 60; j < 90; ++j)
    for (int i = 0; i < 64; ++i) f.valid[std::size_t(j) * 64 + i] = false;
  const auto c = small_cam(20.3, 150, 50, 0, -20, 140);
  int face = 0;
  expect_depths(f, c, [&](int, int r) {
    const double s = ray_slope(c, r);
    double d = s < 0 ? (10 - c.z) / s : INFINITY;
    if (d >= 150 - 90.5 && d < 150 - 59.5) d = 150 - 59.5, ++face;
    return d >= c.near && d <= c.distance ? d : INFINITY;
  });
  EXPECT_GT(face, c.width * 2) << "the view should show the face";
}

namespace {

// `reference`, one sample per pixel, against the oracle on the same field: per patch the share of
// pixels where one sees sky and the other terrain, the depth's relative error where both see
// terrain (mean and worst) and the colour's MAE and worst channel.
struct Agreement {
  double sky_mismatch_share = 0, depth_mean = 0, depth_worst = 0, mae = 0;
  int worst_channel = 0;
};

Agreement compare(const Terrain& terrain, const Scene& scene, const oracle::Field& field, const oracle::Cam& oc) {
  Camera c;
  c.x = oc.x;
  c.y = oc.y;
  c.z = oc.z;
  c.heading_deg = oc.heading_deg;
  c.pitch_deg = oc.pitch_deg;
  c.fov_deg = oc.fov_deg;
  c.width = oc.width;
  c.height = oc.height;
  c.distance = oc.distance;
  c.near = oc.near;
  Quality q = quality_preset("reference");
  q.supersample = 1;
  RenderOptions opt;
  opt.want_depth = true;
  Scene sc = scene;
  sc.sky_flat = kSkyFlat;
  const RenderOutput out = render(terrain, c, sc, q, opt);
  const auto hits = oracle::trace(field, oc);
  Agreement a;
  int both = 0, mismatch = 0;
  double channel_sum = 0;
  for (int r = 0; r < oc.height; ++r)
    for (int col = 0; col < oc.width; ++col) {
      const oracle::Hit& h = hits[std::size_t(r) * oc.width + col];
      const double d = out.depth.at(col, r);
      if (std::isinf(d) != std::isinf(h.d)) ++mismatch;
      if (!std::isinf(d) && !std::isinf(h.d)) {
        const double e = std::abs(d - h.d) / h.d;
        a.depth_mean += e;
        a.depth_worst = std::max(a.depth_worst, e);
        ++both;
      }
      const std::uint8_t* px = out.image.pixel(col, r);
      const double sky[3] = {double(kSkyFlat.r), double(kSkyFlat.g), double(kSkyFlat.b)};
      for (int ch = 0; ch < 3; ++ch) {
        const double want = std::isinf(h.d) ? sky[ch] : std::round(h.rgb[ch]);
        const int diff = int(std::abs(px[ch] - want));
        channel_sum += diff;
        a.worst_channel = std::max(a.worst_channel, diff);
      }
    }
  a.sky_mismatch_share = double(mismatch) / (oc.width * oc.height);
  a.depth_mean = both ? a.depth_mean / both : 0;
  a.mae = channel_sum / (3.0 * oc.width * oc.height);
  EXPECT_GT(both, oc.width * oc.height / 4) << "the patch should show terrain";
  return a;
}

// Bounds per patch, about 1.3x the agreement measured with
//   build/tests/renderer/ray_oracle_test   (it prints each patch's figures)
// exact where it was exact. Depths are compared in float (RenderOutput::depth), so a relative
// depth error of 6e-8 is the rounding of the stored depth, not a disagreement.
struct Bound {
  double sky_mismatch_share, depth_mean, depth_worst, mae;
  int worst_channel;
};

void check(const char* patch, const Agreement& a, const Bound& b) {
  std::printf(
      "oracle vs reference, %s: sky/terrain mismatch %.4f of pixels, depth error mean %.2e worst %.2e, "
      "colour MAE %.4f worst %d\n",
      patch, a.sky_mismatch_share, a.depth_mean, a.depth_worst, a.mae, a.worst_channel);
  EXPECT_LE(a.sky_mismatch_share, b.sky_mismatch_share) << patch;
  EXPECT_LE(a.depth_mean, b.depth_mean) << patch;
  EXPECT_LE(a.depth_worst, b.depth_worst) << patch;
  EXPECT_LE(a.mae, b.mae) << patch;
  EXPECT_LE(a.worst_channel, b.worst_channel) << patch;
}

oracle::Field field_of_comanche(const std::string& color, const std::string& height) {
  const Image rgb = read_png_rgb(shared_data("comanche/" + color));
  const Image z = read_png_rgb(shared_data("comanche/" + height));  // grey: r = g = b = the code
  EXPECT_EQ(rgb.width, z.width);
  EXPECT_EQ(rgb.height, z.height);
  oracle::Field f;
  f.width = z.width;
  f.height = z.height;
  for (int j = 0; j < f.height; ++j)
    for (int i = 0; i < f.width; ++i) {
      f.z.push_back(z.pixel(i, j)[0]);
      const std::uint8_t* p = rgb.pixel(i, j);
      f.rgb.push_back({double(p[0]), double(p[1]), double(p[2])});
    }
  return f;
}

// The same heights and colours as a terrain for the renderer (codes = heights x 256, scale 1/256).
std::shared_ptr<Terrain> terrain_of(const oracle::Field& f) {
  std::vector<std::uint16_t> codes;
  std::vector<Rgb> colors;
  for (std::size_t k = 0; k < f.z.size(); ++k) {
    codes.push_back(std::uint16_t(std::lround(f.z[k] * 256)));
    colors.push_back({std::uint8_t(f.rgb[k][0]), std::uint8_t(f.rgb[k][1]), std::uint8_t(f.rgb[k][2])});
  }
  return make_memory_terrain(f.width, f.height, std::move(codes), std::move(colors), 1.0 / 256, 0, f.periodic);
}

// The project's Longyearbyen DEM (data/, 1332 x 985, 20 m cells, bounded) ingested as `voxel ingest`
// does by default, and the same level-0 heights (cells: metres / 20) and colours for the oracle.
struct Longyearbyen {
  TempDir dir;
  std::shared_ptr<Terrain> terrain;
  oracle::Field field;
  double earth_radius_m = 0;
  Longyearbyen();
};

Longyearbyen::Longyearbyen() {
  const std::string out = dir / "longyearbyen";
  voxel::ingest({.dem = std::string(VOXEL_SOURCE_DIR) + "/data/longyearbyen_DEM_1995.tif", .out = out});
  terrain = open_dataset(out, std::make_shared<TileCache>());
  earth_radius_m = GeoRef::from_manifest(read_manifest(out)).value().earth_radius_m();
  const TerrainInfo& info = terrain->info();
  field.width = info.width;
  field.height = info.height;
  field.periodic = info.periodic;
  field.z.resize(std::size_t(field.width) * field.height);
  field.rgb.resize(field.z.size());
  for (int ty = 0; ty < info.tiles_y(0); ++ty)
    for (int tx = 0; tx < info.tiles_x(0); ++tx) {
      const auto tile = terrain->tile(0, tx, ty);
      for (int j = 0; j < tile->h; ++j)
        for (int i = 0; i < tile->w; ++i) {
          const std::size_t k = std::size_t(j) * tile->w + i;
          const std::size_t at = std::size_t(ty * info.tile_size + j) * field.width + tx * info.tile_size + i;
          EXPECT_NE(int(tile->code[k]), info.nodata_code) << "the DEM has no voids";
          field.z[at] = (info.offset + info.scale * tile->code[k]) / info.cell_size_m;
          field.rgb[at] = {double(tile->color[k].r), double(tile->color[k].g), double(tile->color[k].b)};
        }
    }
}

// Ingested once per process (ctest runs each test in its own), removed at exit.
const Longyearbyen& longyearbyen() {
  static const Longyearbyen l;
  return l;
}

// The oracle's ground height under (x, y), for cameras placed a given height above it.
double ground_cells(const oracle::Field& f, double x, double y) { return oracle::surface(f, x, y).value().z; }

// Rolling hills whose heights are multiples of 1/256 (so the codes above are exact).
oracle::Field hills_field() {
  return field_of(
      256, 256,
      [](int i, int j) {
        const double k = 2 * std::numbers::pi / 256;
        return std::round(256 *
                          (40 + 25 * std::sin(3 * k * i) * std::cos(2 * k * j) + 10 * std::sin(7 * k * (i + j)))) /
               256;
      },
      true);
}

}  // namespace

TEST(RayOracleAgainstReference, ComancheC1WValley) {
  VOXEL_REQUIRE_COMANCHE("C1W.png", "D1.png");
  const auto field = field_of_comanche("C1W.png", "D1.png");
  const auto a = compare(*comanche("C1W.png", "D1.png"), {}, field, small_cam(512, 800, 120, 0, -10, 300));
  // Measured: mismatch 0, depth 1.69e-5 / 1.55e-2 (one grazing pixel), colour MAE 0.0018 / 10.
  check("C1W valley", a, {0, 2.2e-5, 2.0e-2, 0.0024, 13});
}

TEST(RayOracleAgainstReference, ComancheC1WWithCurvature) {
  VOXEL_REQUIRE_COMANCHE("C1W.png", "D1.png");
  auto field = field_of_comanche("C1W.png", "D1.png");
  Scene scene;
  scene.curvature = true;
  scene.earth_radius_m = 2000;  // a small planet, so that the drop shows within the view
  field.curvature_kappa = (1 - scene.refraction) / (2 * scene.earth_radius_m);  // 1 m cells, no exaggeration
  const auto a = compare(*comanche("C1W.png", "D1.png"), scene, field, small_cam(512, 800, 120, 0, -10, 300));
  // Measured: 0, depth 2.15e-8 / 5.88e-8 (the float depth's rounding), colour exact. Without the
  // oracle's curvature: 6.9 % of pixels mismatched, colour MAE 9.3.
  check("C1W curvature", a, {0, 2.8e-8, 7.6e-8, 0, 0});
}

TEST(RayOracleAgainstReference, ComancheC7WHighFlight) {
  VOXEL_REQUIRE_COMANCHE("C7W.png", "D7.png");
  const auto field = field_of_comanche("C7W.png", "D7.png");
  const auto a = compare(*comanche("C7W.png", "D7.png"), {}, field, small_cam(300, 300, 260, 135, -25, 400));
  // Measured: 0, depth 2.31e-8 / 5.94e-8, colour exact.
  check("C7W high flight", a, {0, 3.0e-8, 7.7e-8, 0, 0});
}

TEST(RayOracleAgainstReference, ACliff) {
  const auto field = field_of(
      256, 256, [](int, int j) { return j >= 100 && j < 180 ? 60.0 : 0.0; }, true);
  const auto a = compare(*terrain_of(field), {}, field, small_cam(140, 40, 30, 170, -8, 200));
  // Measured: 0, depth 1.91e-8 / 5.97e-8, colour exact.
  check("cliff", a, {0, 2.5e-8, 7.8e-8, 0, 0});
}

TEST(RayOracleAgainstReference, HillsHalfUnderWater) {
  auto field = hills_field();
  Scene scene;
  scene.sea_level = 40;
  field.sea = 40;
  field.water = {double(scene.water.r), double(scene.water.g), double(scene.water.b)};
  const auto a = compare(*terrain_of(field), scene, field, small_cam(30, 200, 90, 40, -15, 300));
  // Measured: 0, depth 2.21e-8 / 5.68e-8, colour exact.
  check("water", a, {0, 2.9e-8, 7.4e-8, 0, 0});
}

namespace {

// The hills on a bounded 256 x 256 map (its edges out of reach) with a 40 x 30 hole of nodata,
// for the oracle (heights rounded to whole metres: NodataTerrain is 1 m a code) and the renderer.
struct HoledHills {
  oracle::Field field;
  std::unique_ptr<NodataTerrain> terrain;
};

HoledHills holed_hills() {
  HoledHills h{hills_field(), nullptr};
  oracle::Field& field = h.field;
  field.periodic = false;
  field.valid.assign(field.z.size(), true);
  constexpr int kNodata = 65535;
  std::vector<std::uint16_t> codes;
  std::vector<Rgb> colors;
  for (int j = 0; j < 256; ++j)
    for (int i = 0; i < 256; ++i) {
      const std::size_t k = std::size_t(j) * 256 + i;
      const bool hole = i >= 110 && i < 150 && j >= 60 && j < 90;
      field.valid[k] = !hole;
      field.z[k] = std::round(field.z[k]);
      codes.push_back(hole ? kNodata : std::uint16_t(field.z[k]));
      colors.push_back({std::uint8_t(field.rgb[k][0]), std::uint8_t(field.rgb[k][1]), std::uint8_t(field.rgb[k][2])});
    }
  h.terrain = std::make_unique<NodataTerrain>(256, 256, std::move(codes), std::move(colors), kNodata, false);
  return h;
}

}  // namespace

// Bounds of the nodata patches (the far face of the hole, docs/camera.md "Nodata"): before
// `reference` went back to the hole's edge when it stepped out of a hole (renderer/src/reference.cpp),
// 2 of the low view's 2560 pixels were sky in `reference` where the face stands (depth 80.46 and
// 90.5 in the oracle), colour MAE 0.0889, worst 206; the bounds below would fail that.
TEST(RayOracleAgainstReference, HillsWithANodataHole) {
  const HoledHills h = holed_hills();
  const auto a = compare(*h.terrain, {}, h.field, small_cam(128, 150, 80, 0, -20, 100));
  // Measured: 0, depth 1.73e-8 / 5.74e-8 (the float depth's rounding), colour exact.
  check("nodata hole", a, {0, 2.3e-8, 7.5e-8, 0, 0});
}

TEST(RayOracleAgainstReference, HillsWithANodataHoleSeenFromAbove) {
  // Steeply down into the hole from high up: the march's steps over the valid ground before it are
  // long (the gap is large), and most rays through the hole meet its far face.
  const HoledHills h = holed_hills();
  const auto a = compare(*h.terrain, {}, h.field, small_cam(130, 140, 160, 0, -50, 300));
  // Measured: 0, depth 1.81e-8 / 5.78e-8, colour exact (before the fix too).
  check("nodata hole from above", a, {0, 2.4e-8, 7.6e-8, 0, 0});
}

TEST(RayOracleAgainstReference, LongyearbyenValley) {
  const Longyearbyen& l = longyearbyen();
  // 35 % across the map, heading 60, 150 m (7.5 cells) above the ground, 16 km of draw distance.
  const double x = 466, y = 345, z = ground_cells(l.field, x, y) + 7.5;
  Scene scene;
  scene.curvature = false;
  const auto a = compare(*l.terrain, scene, l.field, small_cam(x, y, z, 60, -4, 800));
  // Measured: 0, depth 2.14e-8 / 5.83e-8 (the float depth's rounding), colour exact.
  check("Longyearbyen valley", a, {0, 2.8e-8, 7.6e-8, 0, 0});
}

TEST(RayOracleAgainstReference, LongyearbyenWithCurvature) {
  // The same view with the Earth's curvature as the dataset has it by default (on, R from its
  // ellipsoid at its centre, refraction 0.13): the ground 16 km off drops by about 0.9 cells.
  const Longyearbyen& l = longyearbyen();
  auto field = l.field;
  Scene scene;
  scene.curvature = true;
  scene.earth_radius_m = l.earth_radius_m;
  field.curvature_kappa = l.terrain->info().cell_size_m * (1 - scene.refraction) / (2 * scene.earth_radius_m);
  const double x = 466, y = 345, z = ground_cells(field, x, y) + 7.5;
  const auto a = compare(*l.terrain, scene, field, small_cam(x, y, z, 60, -4, 800));
  // Measured: 0, depth 2.10e-8 / 5.93e-8, colour exact. Without the oracle's curvature: depth
  // 8.08e-5 / 2.05e-3, colour MAE 0.0085, worst 1.
  check("Longyearbyen curvature", a, {0, 2.8e-8, 7.7e-8, 0, 0});
}
