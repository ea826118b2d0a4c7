// Issue 10: Earth curvature and refraction. Over a flat sea-level dataset seen from h = 100 m the
// terrain ends at the dip angle acos(R' / (R' + h)), R' = R / (1 - K), within one pixel row at the
// scale of a 1920 x 1080 image with a 90 degree fov (F = 960; a narrow strip of its centre columns
// is rendered, where the sweep's one-offset-per-depth-step is exact to 1e-3 row).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "image_metrics.hpp"
#include "nodata_terrain.hpp"
#include "test_terrain.hpp"
#include "voxel/core/error.hpp"
#include "voxel/render/render.hpp"

using namespace voxel;
using namespace voxel::test;

namespace {

constexpr double kCell = 100;  // metres
constexpr int kW = 96, kH = 1400;

std::shared_ptr<Terrain> sea_level_plain(bool georeferenced) {
  std::vector<std::uint16_t> codes(std::size_t(kW) * kH, 0);
  std::vector<Rgb> colors(codes.size(), kGround);
  return std::make_shared<NodataTerrain>(kW, kH, std::move(codes), std::move(colors), -1, false, kCell, georeferenced);
}

Camera sea_camera() {
  Camera c{.x = kW / 2.0, .y = kH - 1};
  c.z = 100 / kCell;  // 100 m
  c.heading_deg = 0;  // north, along the map's long side
  c.width = 32;
  c.height = 1080;
  c.fov_deg = 2 * std::atan(16.0 / 960.0) * 180 / std::numbers::pi;  // F = 960 as at 1920 wide
  c.distance = kH - 10;                                              // 139 km, beyond the 38 km horizon
  return c;
}

// First non-sky row of the middle column.
int first_ground_row(const Image& img) {
  for (int r = 0; r < img.height; ++r)
    if (!same_color(img.pixel(img.width / 2, r), kSky, 2)) return r;
  return img.height;
}

}  // namespace

TEST(Curvature, TheSeaEndsAtTheDipAngleInEveryPreset) {
  auto terrain = sea_level_plain(true);
  const Camera c = sea_camera();
  View v(c);
  ASSERT_NEAR(v.focal, 960, 1e-9);
  for (double k : {0.13, 0.0}) {
    Scene scene{.sky_flat = kSky, .refraction = k};
    const double R = scene.earth_radius_m / (1 - k), h = 100;
    const double dip = std::acos(R / (R + h));
    // The ray through row r's centre descends at slope (r + 0.5 - y_h) / F: the first row whose ray
    // goes below the tangent reaches the sea.
    const double edge = v.horizon + v.focal * std::tan(dip) - 0.5;
    const int expected = int(std::ceil(edge));
    for (const std::string name : {"fast", "balanced", "high", "reference"}) {
      const int got = first_ground_row(render(*terrain, c, scene, quality_preset(name)).image);
      EXPECT_NEAR(got, expected, 1) << name << " K = " << k << " (dip row " << edge + 0.5 << ")";
    }
  }
}

TEST(Curvature, IsOffForMapPairsAndWhenTurnedOff) {
  const Camera c = sea_camera();
  View v(c);
  Scene scene{.sky_flat = kSky};
  // Flat without curvature: the ground reaches the draw distance, (h / d_far) F rows below y_h.
  const double flat_edge = v.horizon + v.focal * (100 / kCell) / c.distance - 0.5;
  const int flat = int(std::ceil(flat_edge));
  EXPECT_NEAR(first_ground_row(render(*sea_level_plain(false), c, scene, quality_preset("balanced")).image), flat, 1);
  scene.curvature = false;
  EXPECT_NEAR(first_ground_row(render(*sea_level_plain(true), c, scene, quality_preset("balanced")).image), flat, 1);
  scene.curvature = true;  // on even for a map pair when asked
  EXPECT_GT(first_ground_row(render(*sea_level_plain(false), c, scene, quality_preset("balanced")).image), flat + 2);
  scene.refraction = 1;
  EXPECT_THROW(render(*sea_level_plain(false), c, scene, quality_preset("fast")), Error);
}
