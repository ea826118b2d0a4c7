// Issue 26 in a flyover: frames.json gives each frame the warnings of its view ("no terrain in
// view", "camera below the terrain"; [] for a frame that shows terrain from above it), also for
// frames kept from an earlier run. The real `voxel flyover` over a bounded dataset (keyframes
// must be on it), from its west edge looking across it and looking away from it, and from below
// it; tests/renderer/view_facts_test.cpp has the views from outside the map.
#include <gtest/gtest.h>

#include <fstream>

#include "flyover_test_util.hpp"
#include "support/run_command.hpp"
#include "voxel/render/png.hpp"
#include "wave_dataset.hpp"

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

const voxel::Rgb kSky{10, 20, 250};

bool all_sky(const voxel::Image& img) {
  for (int r = 0; r < img.height; ++r)
    for (int c = 0; c < img.width; ++c) {
      const std::uint8_t* p = img.pixel(c, r);
      if (p[0] != kSky.r || p[1] != kSky.g || p[2] != kSky.b) return false;
    }
  return true;
}

// 128 x 128 cells of 30 m, heights 10..110 m (the wave map), not periodic.
void write_dataset(const fs::path& dir) { flyover_test::write_wave_dataset(dir, 128, {30, 30}); }

// t = 0: half a cell inside the west edge at 300 m (10 cells; the ground is under 4) looking
// east across the map, pitch -10; t = 1: the same place looking west, off the map (its bottom
// row's ray is still 9.7 cells up at the edge); t = 2: over the middle at -50 m, below every height.
const char* const kSpec = R"({"fps": 2, "render": {"width": 64, "height": 40, "quality": "balanced", "fov": 70,
  "distance": 400, "sky": [10, 20, 250]},
  "keyframes": [{"t": 0, "x": 0.5, "y": 64, "alt": 300, "heading": 90, "pitch": -10},
                {"t": 1, "x": 0.5, "y": 64, "alt": 300, "heading": 270, "pitch": -10},
                {"t": 2, "x": 64, "y": 64, "alt": -50, "heading": 270, "pitch": -10}]})";

}  // namespace

TEST(FrameWarnings, FramesJsonFlagsTheFramesThatShowNothing) {
  flyover_test::ScratchDir dir("warnings");
  write_dataset(dir.path);
  const fs::path spec = dir.path / "spec.json", out = dir.path / "out";
  std::ofstream(spec) << kSpec;
  const std::string cmd = std::string(VOXEL_BINARY) + " flyover " + spec.string() + " --dataset " +
                          (dir.path / "ds").string() + " --out " + out.string();
  for (int run = 0; run < 2; ++run) {  // the second run keeps every frame: the flags come from the record
    const auto [status, text] = voxel::test::run_command(cmd);
    ASSERT_EQ(status, 0) << text;
    const json fj = json::parse(std::ifstream(out / "frames.json"));
    ASSERT_EQ(fj["frames"].size(), 5u);
    const json none = json::array(), no_terrain = json::array({"no terrain in view"});
    EXPECT_EQ(fj["frames"][0]["warnings"], none) << "run " << run;
    EXPECT_EQ(fj["frames"][2]["warnings"], no_terrain) << "run " << run;
    EXPECT_EQ(fj["frames"][4]["warnings"], json::array({"camera below the terrain"})) << "run " << run;
    // Every frame: flagged "no terrain in view" exactly when its image is all sky.
    for (const auto& f : fj["frames"]) {
      ASSERT_TRUE(f["warnings"].is_array()) << f.dump();
      const bool flagged =
          std::find(f["warnings"].begin(), f["warnings"].end(), "no terrain in view") != f["warnings"].end();
      EXPECT_EQ(flagged, all_sky(voxel::read_png_rgb((out / f["file"].get<std::string>()).string())))
          << "frame " << f["index"] << " run " << run;
    }
  }
}
