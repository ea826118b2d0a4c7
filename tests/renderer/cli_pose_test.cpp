// `voxel render` stills carry their pose (docs/api.md "Stills carry their pose"): the PNG's iTXt
// (pngcheck -v lists it), the JPEG's and WebP's XMP and --pose-out hold the same JSON, and
// `--camera STILL` renders the same pixels again.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "run_command.hpp"
#include "temp_dir.hpp"
#include "voxel/codec/codec.hpp"
#include "voxel/codec/metadata.hpp"
#include "voxel/codec/png.hpp"
#include "voxel/render/png.hpp"

using namespace voxel;
using namespace voxel::test;

namespace {

std::pair<int, std::string> voxel_cli(const std::string& args) {
  return run_command(std::string(VOXEL_BINARY) + " " + args);
}

// A small generated map pair in the temp dir.
std::string make_pair(const TempDir& dir) {
  Image c(64, 64);
  GreyImage h;
  h.width = h.height = 64;
  h.bits = 8;
  for (int j = 0; j < 64; ++j)
    for (int i = 0; i < 64; ++i) {
      h.value.push_back(std::uint16_t((i * j) % 200));
      std::uint8_t* p = c.pixel(i, j);
      p[0] = std::uint8_t(i * 4), p[1] = std::uint8_t(j * 4), p[2] = 90;
    }
  codec::write_png(dir / "c.png", c);
  codec::write_png(dir / "h.png", h);
  return dir / "c.png" + ":" + dir / "h.png";
}

nlohmann::json pose_of(const std::string& path) {
  auto text = codec::read_pose_text_file(path);
  EXPECT_TRUE(text) << path;
  return text ? nlohmann::json::parse(*text) : nlohmann::json();
}

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// Every value set away from its default, and values that are not short in decimal (x, heading),
// so that a pose that lost a digit or a key renders different pixels.
const std::string kView =
    " --x 10.123456789 --y 50.25 --alt 231.7 --heading 33.33333333333 --pitch -12.3 --fov 70 --width 64 --height 48"
    " --distance 300 --quality fast --sky 203040 --fog 250 --exaggeration 1.5 --sea-level 40 --water 102030"
    " --refraction 0.2 --tolerance 0.75";

}  // namespace

TEST(CliPose, ThePngCarriesThePoseAndRendersItselfAgain) {
  TempDir dir;
  const std::string map = make_pair(dir);
  auto [status, out] =
      voxel_cli("render --map " + map + kView + " --out " + dir / "a.png --pose-out " + dir / "a.json");
  ASSERT_EQ(status, 0) << out;
  const nlohmann::json pose = pose_of(dir / "a.png");
  EXPECT_EQ(pose, nlohmann::json::parse(slurp(dir / "a.json")));
  EXPECT_EQ(pose["voxel"], VOXEL_VERSION);
  EXPECT_EQ(pose["dataset"]["name"], map);
  EXPECT_TRUE(pose["dataset"]["version"].is_string());
  EXPECT_EQ(pose["camera"]["x"], 10.123456789);
  EXPECT_EQ(pose["camera"]["heading"], 33.33333333333);
  EXPECT_EQ(pose["camera"]["width"], 64);
  EXPECT_EQ(pose["scene"]["sky"], "203040");
  EXPECT_EQ(pose["scene"]["exaggeration"], 1.5);
  EXPECT_EQ(pose["quality"]["name"], "fast");
  EXPECT_EQ(pose["quality"]["tolerance"], 0.75);
  const auto [check, listing] = run_command("pngcheck -v " + dir / "a.png");
  EXPECT_EQ(check, 0) << listing;
  EXPECT_NE(listing.find("chunk sRGB"), std::string::npos) << listing;
  EXPECT_NE(listing.find("keyword: voxel:pose"), std::string::npos) << listing;

  // No view flags: everything from the still (quality and scene too), the same pixels.
  std::tie(status, out) = voxel_cli("render --map " + map + " --camera " + dir / "a.png --out " + dir / "b.png");
  ASSERT_EQ(status, 0) << out;
  EXPECT_EQ(read_png_rgb(dir / "b.png").rgb, read_png_rgb(dir / "a.png").rgb);
  EXPECT_EQ(pose_of(dir / "b.png"), pose);
  // The pose file is a camera file too; and a flag still overrides what the still says.
  std::tie(status, out) = voxel_cli("render --map " + map + " --camera " + dir / "a.json --out " + dir / "again.png");
  ASSERT_EQ(status, 0) << out;
  EXPECT_EQ(read_png_rgb(dir / "again.png").rgb, read_png_rgb(dir / "a.png").rgb);
  std::tie(status, out) =
      voxel_cli("render --map " + map + " --camera " + dir / "a.png --pitch -20 --out " + dir / "d.png");
  ASSERT_EQ(status, 0) << out;
  EXPECT_EQ(pose_of(dir / "d.png")["camera"]["pitch"], -20);
  EXPECT_NE(read_png_rgb(dir / "d.png").rgb, read_png_rgb(dir / "a.png").rgb);
}

TEST(CliPose, JpegAndWebpCarryTheSamePoseAndRenderThemselvesAgain) {
  TempDir dir;
  const std::string map = make_pair(dir);
  ASSERT_EQ(voxel_cli("render --map " + map + kView + " --out " + dir / "a.png").first, 0);
  const nlohmann::json pose = pose_of(dir / "a.png");
  for (const std::string ext : {"jpg", "webp"}) {
    const std::string still = dir / ("s." + ext), again = dir / ("t." + ext);
    auto [status, out] = voxel_cli("render --map " + map + kView + " --out " + still);
    ASSERT_EQ(status, 0) << out;
    EXPECT_EQ(pose_of(still), pose) << ext;
    std::tie(status, out) = voxel_cli("render --map " + map + " --camera " + still + " --out " + again);
    ASSERT_EQ(status, 0) << out;
    std::ifstream a(still, std::ios::binary), b(again, std::ios::binary);
    const std::string x((std::istreambuf_iterator<char>(a)), {}), y((std::istreambuf_iterator<char>(b)), {});
    EXPECT_EQ(x, y) << ext << ": the same pixels, pose and encoder make the same bytes";
  }
}

TEST(CliPose, AStillWithoutAPoseIsRefusedNamingTheFile) {
  TempDir dir;
  const std::string map = make_pair(dir);
  auto [status, out] = voxel_cli("render --map " + map + " --camera " + dir / "h.png --out " + dir / "o.png");
  EXPECT_EQ(status, 2) << out;
  EXPECT_NE(out.find(dir / "h.png"), std::string::npos) << out;
  EXPECT_NE(out.find("has no pose"), std::string::npos) << out;
  std::ofstream(dir / "bad.png") << "not a png";
  std::tie(status, out) = voxel_cli("render --map " + map + " --camera " + dir / "bad.png --out " + dir / "o.png");
  EXPECT_EQ(status, 2) << out;
  EXPECT_NE(out.find("has no pose"), std::string::npos) << out;
}
