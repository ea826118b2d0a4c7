// Every preset against `reference` on real Comanche scenes: mean absolute RGB error and PSNR
// within bounds per preset and per view, and error falling as the work counted (sample columns x
// depth steps) rises from fast to balanced to high.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>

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

// Bounds per view and per preset: MAE (0..255) at most about 1.3x the measured figure, PSNR (dB) at
// least 1 dB under it. Measured with
//   build/tests/renderer/quality_test --gtest_filter='*C1W*:*C7W*'   (it prints MAE and PSNR)
// (docs/accuracy.md has the full table on more views).
struct Bound {
  const char* quality;
  double max_mae, min_psnr;
};
using Bounds = std::array<Bound, 3>;
// C1W valley, low flight: measured fast 2.064 / 33.12, balanced 0.915 / 35.19, high 0.351 / 44.46.
constexpr Bounds kC1WBounds = {{{"fast", 2.68, 32.1}, {"balanced", 1.19, 34.2}, {"high", 0.46, 43.5}}};
// C7W, high flight: measured fast 3.969 / 28.87, balanced 1.855 / 32.51, high 0.458 / 44.71.
constexpr Bounds kC7WBounds = {{{"fast", 5.16, 27.9}, {"balanced", 2.41, 31.5}, {"high", 0.60, 43.7}}};

void check_scene(const Scenario& s, const Bounds& bounds) {
  auto terrain = comanche(s.color, s.height);
  Image ref = render(*terrain, s.camera, {}, quality_preset("reference")).image;
  double previous_error = 1e9;
  for (const Bound& b : bounds) {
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
  check_scene({"C1W.png", "D1.png", make_camera(512, 800, 120, 0, -10)}, kC1WBounds);
}

TEST(QualityAgainstReference, C7WHighFlight) {
  VOXEL_REQUIRE_COMANCHE("C7W.png", "D7.png");
  check_scene({"C7W.png", "D7.png", make_camera(300, 300, 260, 135, -25)}, kC7WBounds);
}

// The presets' order by work counted, not by time (wall time under a loaded machine orders
// nothing): each preset does more sample-column steps than the one before it.
TEST(QualityAgainstReference, WorkRisesFromFastToHigh) {
  VOXEL_REQUIRE_COMANCHE("C1W.png", "D1.png");
  auto terrain = comanche("C1W.png", "D1.png");
  Camera c = make_camera(512, 800, 120, 0, -10);
  c.width = 640;
  c.height = 480;
  std::uint64_t previous = 0;
  for (const char* q : {"fast", "balanced", "high"}) {
    const RenderStats stats = render(*terrain, c, {}, quality_preset(q)).stats;
    std::cout << "  " << q << ": " << stats.column_steps << " column steps, " << stats.depth_steps << " depth steps\n";
    EXPECT_GT(stats.column_steps, previous) << q;
    previous = stats.column_steps;
  }
}
