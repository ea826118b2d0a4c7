// Every preset against `reference` on real Comanche scenes: mean absolute RGB error and PSNR
// within stated bounds, and error falling as time rises from fast to balanced to high.
#include <gtest/gtest.h>

#include "image_metrics.hpp"
#include "test_terrain.hpp"
#include "voxel/render/render.hpp"

using namespace voxel;
using namespace voxel::test;

namespace {

struct Scenario {
  const char* color;
  const char* height;
  Camera camera;
};

Camera make_camera(double x, double y, double z, double heading, double pitch) {
  return Camera{
      .x = x, .y = y, .z = z, .heading_deg = heading, .pitch_deg = pitch, .width = 240, .height = 160, .distance = 800};
}

// Bounds, measured on these scenes with margin (docs/accuracy.md has the full table):
// mean absolute error (0..255) at most, and PSNR (dB) at least.
struct Bound {
  const char* quality;
  double max_mae, min_psnr;
};
constexpr Bound kBounds[] = {{"fast", 6, 25}, {"balanced", 3, 30}, {"high", 1.5, 38}};

void check_scene(const Scenario& s) {
  auto terrain = comanche(s.color, s.height);
  Image ref = render(*terrain, s.camera, {}, quality_preset("reference")).image;
  double previous_error = 1e9;
  for (const Bound& b : kBounds) {
    RenderOutput out = render(*terrain, s.camera, {}, quality_preset(b.quality));
    double mae = mean_abs_error(out.image, ref), p = psnr(out.image, ref);
    std::cout << "  " << s.color << " " << b.quality << ": MAE " << mae << ", PSNR " << p << " dB, " << out.stats.ms
              << " ms\n";
    EXPECT_LE(mae, b.max_mae) << b.quality;
    EXPECT_GE(p, b.min_psnr) << b.quality;
    EXPECT_LT(mae, previous_error) << b.quality << " should be closer to reference than the preset before it";
    previous_error = mae;
  }
}

}  // namespace

TEST(QualityAgainstReference, C1WValleyLowFlight) {
  VOXEL_REQUIRE_COMANCHE("C1W.png", "D1.png");
  check_scene({"C1W.png", "D1.png", make_camera(512, 800, 120, 0, -10)});
}

TEST(QualityAgainstReference, C7WHighFlight) {
  VOXEL_REQUIRE_COMANCHE("C7W.png", "D7.png");
  check_scene({"C7W.png", "D7.png", make_camera(300, 300, 260, 135, -25)});
}

TEST(QualityAgainstReference, TimeRisesFromFastToHigh) {
  VOXEL_REQUIRE_COMANCHE("C1W.png", "D1.png");
  auto terrain = comanche("C1W.png", "D1.png");
  Camera c = make_camera(512, 800, 120, 0, -10);
  c.width = 640;
  c.height = 480;
  double previous = 0;
  for (const char* q : {"fast", "balanced", "high"}) {
    double best = 1e9;
    for (int i = 0; i < 3; ++i) best = std::min(best, render(*terrain, c, {}, quality_preset(q)).stats.ms);
    EXPECT_GT(best, previous) << q;
    previous = best;
  }
}
