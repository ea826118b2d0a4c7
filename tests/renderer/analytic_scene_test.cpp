// Scenes whose image the contract gives in closed form: flat ground seen from a height, and a
// single wall at a known depth. Every quality is held to the formula; `reference` to the pixel.
#include <gtest/gtest.h>

#include <cmath>

#include "image_metrics.hpp"
#include "test_terrain.hpp"
#include "voxel/render/render.hpp"

using namespace voxel;
using namespace voxel::test;

namespace {

Quality reference_one_sample() {
  Quality q = quality_preset("reference");
  q.supersample = 1;
  return q;
}

// First ground row per the contract for flat ground at height h: the smallest r whose ray meets
// the plane within [near, far].
int first_ground_row(const Camera& c, double h) {
  View v(c);
  for (int r = 0; r < c.height; ++r) {
    double s = v.slope_at(r + 0.5);
    if (s >= 0) continue;
    double d = (h - c.z) / s;
    if (d >= c.near && d <= c.distance) return r;
  }
  return c.height;
}

// Flat periodic ground at height 20 whose red channel is the cell's row j (mod 256).
std::shared_ptr<Terrain> striped_ground() {
  const int n = 512;
  std::vector<Rgb> colors(std::size_t(n) * n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) colors[std::size_t(j) * n + i] = {std::uint8_t(j & 255), 100, 100};
  return make_memory_terrain(n, n, std::vector<std::uint16_t>(colors.size(), 20), colors, 1.0, 0.0, true, "rows");
}

// A camera at (100.5, 250.5) looking north over the stripes (rows 10..250 within its 240 cells).
Camera over_stripes(double z, double pitch) {
  return Camera{.x = 100.5, .y = 250.5, .z = z, .pitch_deg = pitch, .width = 160, .height = 120, .distance = 240};
}

}  // namespace

struct FlatCase {
  double pitch, fov;
};

class FlatGround : public ::testing::TestWithParam<FlatCase> {};

TEST_P(FlatGround, GroundAndSkyRowsMatchTheFormula) {
  auto terrain = flat_terrain(512, 512, 20, true);
  Scene scene{.sky_flat = kSky};
  Camera c{.x = 100.3,
           .y = 200.7,
           .z = 70,
           .heading_deg = 37,
           .pitch_deg = GetParam().pitch,
           .fov_deg = GetParam().fov,
           .width = 160,
           .height = 120,
           .distance = 900};
  const int expected = first_ground_row(c, 20);
  for (const std::string name : {"fast", "balanced", "high", "reference-1spp"}) {
    Quality q = name == "reference-1spp" ? reference_one_sample() : quality_preset(name);
    Image img = render(*terrain, c, scene, q).image;
    // `reference` is exact; the sweeps stop at their last depth step before `far`, which can
    // move the far edge of the ground by at most one row here.
    const int tolerance = q.reference ? 0 : 1;
    for (int col = 0; col < c.width; col += 7) {
      int first = c.height;
      for (int r = 0; r < c.height; ++r)
        if (!same_color(img.pixel(col, r), kSky, 2)) {
          first = r;
          break;
        }
      EXPECT_NEAR(first, expected, tolerance) << name << " column " << col;
      // With n x n samples per pixel the boundary row is a blend of sky and ground.
      for (int r = first + (q.supersample > 1 ? 1 : 0); r < c.height; ++r)
        ASSERT_TRUE(same_color(img.pixel(col, r), kGround, 1)) << name << " row " << r << " column " << col;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(PitchesAndFovs, FlatGround,
                         ::testing::Values(FlatCase{0, 90}, FlatCase{-20, 90}, FlatCase{15, 90}, FlatCase{0, 30},
                                           FlatCase{-10, 150}, FlatCase{-45, 60}),
                         [](const auto& info) {
                           return "pitch" + std::to_string(int(info.param.pitch + 100)) + "_fov" +
                                  std::to_string(int(info.param.fov));
                         });

TEST(FlatGround, HorizonRowIsTheContractsForAFarDrawDistance) {
  auto terrain = flat_terrain(256, 256, 0, true);
  Scene scene{.sky_flat = kSky};
  Camera c{.z = 10, .pitch_deg = 5, .width = 64, .height = 200, .distance = 1e6};
  View v(c);
  Image img = render(*terrain, c, scene, reference_one_sample()).image;
  // Rows whose centre is below the horizon row show ground; above it, sky.
  const int horizon_row = int(std::floor(v.horizon));
  for (int r = 0; r < c.height; ++r) {
    bool ground = r + 0.5 > v.horizon + c.z * v.focal / c.distance;
    EXPECT_EQ(!same_color(img.pixel(32, r), kSky), ground) << "row " << r << " horizon " << v.horizon;
  }
  EXPECT_TRUE(same_color(img.pixel(32, horizon_row - 1), kSky));
  EXPECT_TRUE(same_color(img.pixel(32, horizon_row + 1), kGround));
}

// Flat ground whose red channel is the cell's row j: looking down from above, the bottom rows
// show the ground the contract puts there (the steps before any terrain can be on screen are
// skipped, render.cpp: skipping one too many would paint the bottom rows with a farther row's
// colour, since the first span drawn reaches down to the bottom).
TEST(FlatGround, TheBottomRowShowsTheGroundUnderItsRay) {
  const auto terrain = striped_ground();
  Scene scene{.sky_flat = kSky};
  struct Case {
    double z, pitch;
  };
  for (const Case k : {Case{70, -20}, Case{200, -45}, Case{30, -5}, Case{120, -70}}) {
    const Camera c = over_stripes(k.z, k.pitch);
    const View v(c);
    for (const std::string name : {"fast", "balanced", "high"}) {
      const Quality q = quality_preset(name);
      const Image img = render(*terrain, c, scene, q).image;
      // The centre column looks north (-y); its bottom row's ray meets the ground at depth d.
      const double d = (20 - c.z) / v.slope_at(c.height - 0.5);
      ASSERT_LT(d, 240);
      // Within a depth step of the sweep there (and a cell of sampling): the row's red is j.
      const double step = std::max(q.step_min, q.step_growth * d) + 1;
      EXPECT_NEAR(img.pixel(c.width / 2, c.height - 1)[0], c.y - d, step)
          << name << " z " << k.z << " pitch " << k.pitch << " d " << d;
    }
  }
}

// A flat span stands for the ground between its step and the one before; projected at its own
// depth (span_shift 0, the classic loop) every span is the colour of its far end, a bias of half
// a step. Shifted a quarter or half a step on (span_shift, `fast`: 0.25), flat ground whose colour
// changes along the view is closer to the exact image.
TEST(FlatGround, ShiftedFlatSpansAreCloserToTheExactColours) {
  const auto terrain = striped_ground();
  Scene scene{.sky_flat = kSky};
  const Camera c = over_stripes(60, -25);
  const Image exact = render(*terrain, c, scene, reference_one_sample()).image;
  auto error_at = [&](double shift) {
    Quality q = quality_preset("fast");
    q.span_shift = shift;
    q.lod_bias = 0;  // the shift alone: coarser levels blur the stripes for every shift
    return mean_abs_error(render(*terrain, c, scene, q).image, exact);
  };
  const double classic = error_at(0), quarter = error_at(0.25), half = error_at(0.5);
  EXPECT_LT(quarter, 0.75 * classic) << classic << " " << quarter;  // measured 0.64x
  EXPECT_LT(half, 0.55 * classic) << classic << " " << half;        // measured 0.42x
  EXPECT_EQ(quality_preset("fast").span_shift, 0.25);
}

// A wall of height 60 over rows [300, 310) of a flat map; the camera at y = 400 looks north.
TEST(Wall, CoversThePredictedRows) {
  auto terrain = wall_terrain(512, 512, 300, 10, 60);
  Scene scene{.sky_flat = kSky};
  Camera c{.x = 256, .y = 400, .z = 30, .width = 101, .height = 300, .distance = 2000};
  View v(c);
  // The exact (bilinear) surface: the wall's top plateau begins at the centre of its last row
  // (y = 309.5), the ground in front ends at the centre of the first row after it (y = 310.5).
  const double d_top = 400 - 309.5, d_base = 400 - 310.5;
  const double top_row = v.row_of(60, c.z, d_top);   // silhouette: camera is below the top
  const double base_row = v.row_of(0, c.z, d_base);  // where the ground in front meets the ramp
  RenderOptions with_depth;
  with_depth.want_depth = true;
  for (const std::string name : {"fast", "balanced", "high", "reference"}) {
    Quality q = quality_preset(name);
    RenderOutput out = render(*terrain, c, scene, q, with_depth);
    const int col = 50;
    // Wall rows: depth within the wall's front cell [89.5, 90.5] (nearest sampling: exactly 90),
    // widened by one depth step of the sweep, whose depths are exact only to a step.
    const double step = q.reference ? 0.01 : std::max(q.step_min, q.step_growth * 90);
    int first_wall = -1, last_wall = -1;
    for (int r = 0; r < c.height; ++r) {
      float d = out.depth.at(col, r);
      if (d >= 89.5 - step && d <= 90.5 + step) {
        if (first_wall < 0) first_wall = r;
        last_wall = r;
      }
    }
    ASSERT_GE(first_wall, 0) << name;
    // Nearest sampling puts the face at the cell edge y = 310 (depth 90): a fraction of a row.
    EXPECT_NEAR(first_wall, top_row, 1.5) << name;
    EXPECT_NEAR(last_wall + 1, base_row, 1.5) << name;
    const std::uint8_t* top = out.image.pixel(col, first_wall + 1);
    EXPECT_TRUE(top[0] > 150 && top[1] < 80) << name << ": the top of the wall is red";
    // Everything above the wall is sky: nothing lies behind it higher than it.
    for (int r = 0; r + 1 < first_wall; ++r)
      ASSERT_TRUE(same_color(out.image.pixel(col, r), kSky, 2)) << name << " row " << r;
  }
}
