// Golden images: each preset on a generated terrain, against PNGs in tests/golden/, with a stated
// tolerance (mean absolute error <= 0.5 and no pixel channel off by more than 64: small numeric
// drift passes, a changed algorithm does not). Regenerate on purpose only:
//   VOXEL_REGENERATE_GOLDEN=1 build/tests/renderer/golden_test
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "image_metrics.hpp"
#include "test_terrain.hpp"
#include "voxel/codec/png.hpp"
#include "voxel/render/png.hpp"
#include "voxel/render/render.hpp"

using voxel::codec::write_png;

using namespace voxel;
using namespace voxel::test;

class Golden : public ::testing::TestWithParam<std::string> {};

TEST_P(Golden, PresetMatchesItsGoldenImage) {
  const std::string quality = GetParam();
  auto terrain = hills_terrain(256);
  Camera c;
  c.x = 30.5;
  c.y = 200.25;
  c.z = 85;
  c.heading_deg = 25;
  c.pitch_deg = -12;
  c.width = 160;
  c.height = 100;
  c.distance = 700;
  Scene scene;
  scene.fog_distance = 900;
  Image img = render(*terrain, c, scene, quality_preset(quality)).image;
  const std::string path = std::string(VOXEL_SOURCE_DIR) + "/tests/golden/hills_" + quality + ".png";
  if (std::getenv("VOXEL_REGENERATE_GOLDEN")) {
    write_png(path, img);
    GTEST_SKIP() << "regenerated " << path;
  }
  ASSERT_TRUE(std::filesystem::exists(path)) << path << " is missing: regenerate on purpose (see the header)";
  Image golden = read_png_rgb(path);
  ASSERT_EQ(golden.width, img.width);
  ASSERT_EQ(golden.height, img.height);
  EXPECT_LE(mean_abs_error(img, golden), 0.5) << quality;
  int worst = 0;
  for (std::size_t i = 0; i < img.rgb.size(); ++i) worst = std::max(worst, std::abs(img.rgb[i] - golden.rgb[i]));
  EXPECT_LE(worst, 64) << quality;
}

INSTANTIATE_TEST_SUITE_P(Presets, Golden, ::testing::Values("fast", "balanced", "high", "reference"));
