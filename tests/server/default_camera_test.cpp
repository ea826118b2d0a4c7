// Issue 29: one default camera. GET /v1/render without x/y/alt renders the dataset's
// suggested_camera (the one GET /v1/datasets/NAME lists and the viewer starts from), and
// `voxel render` without a camera renders the same pixels.
#include <gtest/gtest.h>

#include <fstream>

#include "http_fixture.hpp"
#include "still_pose.hpp"
#include "support/run_command.hpp"
#include "voxel/render/png.hpp"

class ServerDefaultCamera : public voxel::test::HttpSuite {};

using voxel::test::pose_of;

TEST_F(ServerDefaultCamera, HttpCliAndTheDescriptionAgree) {
  auto c = client();
  auto info = c.Get("/v1/datasets/hills");
  ASSERT_TRUE(info);
  ASSERT_EQ(info->status, 200) << info->body;
  const nlohmann::json suggested = voxel::test::parse_json(info->body)["suggested_camera"];
  auto png = c.Get("/v1/render?dataset=hills&width=96&height=64&quality=fast");
  ASSERT_TRUE(png);
  ASSERT_EQ(png->status, 200) << png->body;
  const nlohmann::json cam = pose_of(png->body)["camera"];
  for (const char* key : {"x", "y", "heading", "pitch", "distance"}) EXPECT_EQ(cam[key], suggested[key]) << key;
  EXPECT_NEAR(cam["alt"].get<double>(), suggested["alt"].get<double>(), 1e-9 * suggested["alt"].get<double>());

  const std::string out = *dir_ / "default.png";
  const auto [status, text] =
      voxel::test::run_command(std::string(VOXEL_BINARY) + " render --dataset " + (*dir_ / "datasets/hills") +
                               " --width 96 --height 64 --quality fast --out " + out);
  ASSERT_EQ(status, 0) << text;
  EXPECT_EQ(voxel::read_png_rgb(out).rgb, voxel::test::decode_png_rgb(png->body).rgb);

  // A value given replaces the suggested one; the rest stays suggested.
  auto pitched = c.Get("/v1/render?dataset=hills&width=96&height=64&quality=fast&pitch=-40");
  ASSERT_TRUE(pitched);
  ASSERT_EQ(pitched->status, 200) << pitched->body;
  const nlohmann::json p = pose_of(pitched->body)["camera"];
  EXPECT_EQ(p["pitch"], -40);
  EXPECT_EQ(p["x"], suggested["x"]);
  EXPECT_NE(pitched->get_header_value("ETag"), png->get_header_value("ETag"));
  // alt_ref=agl needs an alt.
  voxel::test::expect_json_error(c.Get("/v1/render?dataset=hills&alt_ref=agl"), 400, "alt_ref", "agl without alt");
}
