// GET /v1/render stills carry their pose (docs/api.md): PNG iTXt, JPEG and WebP XMP, depth PNGs
// too; the bytes stay a function of what the ETag hashes; and `voxel render --camera` renders a
// server's still again to the same pixels.
#include <gtest/gtest.h>

#include <fstream>

#include "http_fixture.hpp"
#include "still_pose.hpp"
#include "support/run_command.hpp"
#include "voxel/render/png.hpp"

using voxel::test::hills_query;

class ServerPose : public voxel::test::HttpSuite {};

using voxel::test::pose_of;

TEST_F(ServerPose, EveryFormatCarriesTheSamePose) {
  auto c = client();
  auto png = c.Get(hills_query("&fog=300&sky=102030").c_str());
  ASSERT_TRUE(png);
  ASSERT_EQ(png->status, 200) << png->body;
  const nlohmann::json pose = pose_of(png->body);
  EXPECT_EQ(pose["voxel"], VOXEL_VERSION);
  EXPECT_EQ(pose["dataset"]["name"], "hills");
  EXPECT_FALSE(pose["dataset"]["version"].get<std::string>().empty());
  EXPECT_EQ(pose["camera"]["x"], 150);
  EXPECT_EQ(pose["camera"]["y"], 190);
  EXPECT_EQ(pose["camera"]["alt"], 150);
  EXPECT_EQ(pose["camera"]["pitch"], -20);
  EXPECT_EQ(pose["camera"]["width"], 96);
  EXPECT_EQ(pose["scene"]["fog"], 300);
  EXPECT_EQ(pose["scene"]["sky"], "102030");
  EXPECT_EQ(pose["quality"]["name"], "fast");
  for (const std::string format : {"jpeg", "webp", "depth"}) {
    auto r = c.Get(hills_query("&fog=300&sky=102030&format=" + format).c_str());
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 200) << r->body;
    EXPECT_EQ(pose_of(r->body), pose) << format;
  }
  // The same request twice: the same ETag and the same bytes, pose and all.
  auto again = c.Get(hills_query("&fog=300&sky=102030").c_str());
  ASSERT_TRUE(again);
  EXPECT_EQ(again->get_header_value("ETag"), png->get_header_value("ETag"));
  if (again->body != png->body) {  // (once under ASan in CI, not reproduced: say which side differs)
    const auto a = voxel::test::decode_png_rgb(png->body), b = voxel::test::decode_png_rgb(again->body);
    std::size_t differ = 0;
    for (std::size_t i = 0; i < std::min(a.rgb.size(), b.rgb.size()); ++i) differ += a.rgb[i] != b.rgb[i];
    ADD_FAILURE() << "the same request twice gave different bytes (" << png->body.size() << " and "
                  << again->body.size() << "): " << differ << " of " << a.rgb.size()
                  << " channel values differ (0: the encoder's bytes, else the render's pixels)";
  }
}

TEST_F(ServerPose, TheCliRendersAServersStillAgainToTheSamePixels) {
  auto c = client();
  auto png = c.Get(hills_query("&fov=70.5&exaggeration=1.5").c_str());
  ASSERT_TRUE(png);
  ASSERT_EQ(png->status, 200) << png->body;
  const std::string still = *dir_ / "server.png", again = *dir_ / "again.png";
  std::ofstream(still, std::ios::binary) << png->body;
  const auto [status, out] =
      voxel::test::run_command(std::string(VOXEL_BINARY) + " render --dataset " + (*dir_ / "datasets/hills") +
                               " --camera " + still + " --out " + again);
  ASSERT_EQ(status, 0) << out;
  EXPECT_EQ(voxel::read_png_rgb(again).rgb, voxel::read_png_rgb(still).rgb);
  std::ifstream f(again, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(f)), {});
  EXPECT_EQ(pose_of(bytes)["camera"], pose_of(png->body)["camera"]);
}
