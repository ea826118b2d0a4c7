// The `voxel render` / `voxel info` / `voxel bench` commands as a user runs them.
#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "map_pair_files.hpp"
#include "run_command.hpp"
#include "temp_dir.hpp"
#include "test_terrain.hpp"
#include "voxel/codec/codec.hpp"
#include "voxel/codec/png.hpp"
#include "voxel/render/png.hpp"

using namespace voxel;
using namespace voxel::test;

namespace {

struct Run {
  int status;          // the exit code (-1 if it did not exit)
  std::string output;  // stdout and stderr
};

Run run(const std::string& args) {
  auto [status, output] = run_command(std::string(VOXEL_BINARY) + " " + args);
  return {status, std::move(output)};
}

// A small generated map pair in the temp dir: heights (i * j) % 200.
std::string make_pair(const TempDir& dir) {
  return write_map_pair_files(dir, [](int i, int j) { return (i * j) % 200; });
}

}  // namespace

TEST(Cli, RenderWritesThePngItWasAskedFor) {
  TempDir dir;
  auto map = make_pair(dir);
  auto r = run("render --map " + map +
               " --x 10 --y 50 --alt 250 --heading 0 --pitch -10 --fov 90 --width 64 --height 48"
               " --distance 300 --quality fast --sky 102030 --fog 200 --out " +
               dir / "o.png");
  ASSERT_EQ(r.status, 0) << r.output;
  auto header = read_png_header(dir / "o.png");
  EXPECT_EQ(header.width, 64);
  EXPECT_EQ(header.height, 48);
  Image img = read_png_rgb(dir / "o.png");
  EXPECT_EQ(img.at(0, 0), (Rgb{0x10, 0x20, 0x30}));  // flat sky colour at the top
}

TEST(Cli, RenderWritesJpegAndWebpByTheExtension) {
  TempDir dir;
  auto map = make_pair(dir);
  const std::string view = "render --map " + map +
                           " --x 10 --y 50 --alt 250 --pitch -10 --width 64 --height 48"
                           " --distance 300 --quality fast --out ";
  ASSERT_EQ(run(view + dir / "o.png").status, 0);
  Image png = read_png_rgb(dir / "o.png");
  auto bytes = [](const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(f), {});
  };
  for (std::string name : {"o.jpg", "o.JPEG", "o.webp"}) {
    auto r = run(view + dir / name + " --jpeg-quality 95");
    ASSERT_EQ(r.status, 0) << r.output;
    auto b = bytes(dir / name);
    Image img = name.find("webp") != std::string::npos ? codec::decode_webp(b.data(), b.size())
                                                       : codec::decode_jpeg(b.data(), b.size());
    // A 64x48 view of a map whose heights jump every cell (edges everywhere): measured 23.2 dB.
    EXPECT_GE(codec::psnr(png, img), 21.0) << name;
  }
  auto low = run(view + dir / "q.jpg --jpeg-quality 10");
  ASSERT_EQ(low.status, 0) << low.output;
  EXPECT_LT(bytes(dir / "q.jpg").size(), bytes(dir / "o.jpg").size());
  auto bad = run(view + dir / "o.tif");
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.output.find("--out"), std::string::npos) << bad.output;
  auto badq = run(view + dir / "o.jpg --jpeg-quality 0");
  EXPECT_NE(badq.status, 0);
  EXPECT_NE(badq.output.find("--jpeg-quality"), std::string::npos) << badq.output;
}

TEST(Cli, BadParametersExitNonZeroNamingTheParameter) {
  TempDir dir;
  auto map = make_pair(dir);
  auto base = "render --map " + map + " --out " + dir / "o.png";
  struct Case {
    std::string args, needle;
  } cases[] = {{" --fov 0", "--fov"},
               {" --fov nan", "--fov"},
               {" --pitch 95", "--pitch"},
               {" --width 0", "--width"},
               {" --height 100000000", "--height"},
               {" --distance -1", "--distance"},
               {" --x inf", "--x"},
               {" --quality ultra", "quality"},
               {" --sky 12345", "--sky"},
               {" --fog 0", "--fog"},
               {" --refraction 1", "--refraction"}};
  for (const auto& c : cases) {
    auto r = run(base + c.args);
    EXPECT_NE(r.status, 0) << c.args;
    EXPECT_NE(r.output.find(c.needle), std::string::npos) << c.args << ": " << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir / "o.png")) << c.args;
  }
  auto missing = run("render --map " + dir / "none.png:" + dir / "h.png --out " + dir / "o.png");
  EXPECT_NE(missing.status, 0);
  EXPECT_NE(missing.output.find("none.png"), std::string::npos) << missing.output;
  auto both = run("render --out " + dir / "o.png");
  EXPECT_NE(both.status, 0);
  EXPECT_NE(both.output.find("--map"), std::string::npos) << both.output;
}

// The renderer names its own fields (camera.fov_deg); voxel render names the flag the user gave,
// through the server's parameter table (one vocabulary, issue 12).
TEST(Cli, RendererErrorsNameTheFlag) {
  TempDir dir;
  auto map = make_pair(dir);
  auto base = "render --map " + map + " --out " + dir / "o.png";
  struct Case {
    std::string args, flag, message;
  } cases[] = {{" --fov 0.05", "--fov: ", "0.05 is outside [0.1, 179] degrees"},
               {" --fov 179.5", "--fov: ", "179.5 is outside [0.1, 179] degrees"},
               {" --pitch -90", "--pitch: ", "-90 is outside (-90, 90) degrees"},
               {" --fog -2", "--fog: ", "-2 must be a distance > 0 cells"},
               {" --sea-level nan", "--sea-level: ", "must be a finite height in metres"},
               {" --alt inf", "--alt: ", "inf is not a finite number"}};
  for (const auto& c : cases) {
    auto r = run(base + c.args);
    EXPECT_EQ(r.status, 2) << c.args << ": " << r.output;  // bad input
    EXPECT_NE(r.output.find(c.flag + c.message), std::string::npos) << c.args << ": " << r.output;
    EXPECT_EQ(r.output.find("camera."), std::string::npos) << c.args << ": " << r.output;
    EXPECT_EQ(r.output.find("scene."), std::string::npos) << c.args << ": " << r.output;
  }
}

TEST(Cli, CameraFileGivesTheCameraAndFlagsOverrideIt) {
  TempDir dir;
  auto map = make_pair(dir);
  std::ofstream(dir / "cam.json") << R"({"x": 10, "y": 50, "alt": 250, "heading": 0, "pitch": -10, "fov": 90,
                                         "width": 40, "height": 30, "distance": 300})";
  auto r =
      run("render --map " + map + " --camera " + dir / "cam.json --width 50 --quality fast --out " + dir / "o.png");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(read_png_header(dir / "o.png").width, 50);
  EXPECT_EQ(read_png_header(dir / "o.png").height, 30);
  std::ofstream(dir / "bad.json") << R"({"x": "ten"})";
  r = run("render --map " + map + " --camera " + dir / "bad.json --out " + dir / "o2.png");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("'x'"), std::string::npos) << r.output;
}

TEST(Cli, BenchPrintsAJsonSummaryOnItsLastLine) {
#ifndef VOXEL_HAVE_BENCH
  GTEST_SKIP() << "voxel-bench is not built here (VOXEL_BENCHMARKS=OFF)";
#endif
  TempDir dir;
  auto map = make_pair(dir);
  auto r = run("bench --map " + map + " --x 10 --y 50 --alt 250 --width 64 --height 48 --quality fast --frames 3");
  ASSERT_EQ(r.status, 0) << r.output;
  auto last = r.output.substr(r.output.rfind('{'));
  auto j = nlohmann::json::parse(last);
  EXPECT_EQ(j["quality"], "fast");
  EXPECT_EQ(j["frames"], 3);
  EXPECT_EQ(j["width"], 64);
  EXPECT_GT(j["ms_median"].get<double>(), 0);
  EXPECT_LE(j["ms_min"].get<double>(), j["ms_median"].get<double>());
}

TEST(Cli, InfoDescribesAMapPair) {
  TempDir dir;
  auto map = make_pair(dir);
  auto r = run("info --map " + map + " --json");
  ASSERT_EQ(r.status, 0) << r.output;
  auto j = nlohmann::json::parse(r.output.substr(r.output.find('{')));
  EXPECT_EQ(j["width"], 64);
  EXPECT_EQ(j["periodic"], true);
  EXPECT_NEAR(j["max_m"].get<double>(), 199, 1e-9);
}
