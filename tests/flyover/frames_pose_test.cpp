// Issue 29, stills that carry their pose: a flyover's frames.json lists every frame of the plan
// with its pose whether or not the frame is kept (a range, a video without PNGs), and a frame's
// pose renders that frame again with `voxel render --camera`.
#include <gtest/gtest.h>

#include <fstream>

#include "flyover_test_util.hpp"
#include "support/run_command.hpp"
#include "voxel/flyover/video.hpp"
#include "voxel/render/png.hpp"
#include "wave_dataset.hpp"

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

std::pair<int, std::string> run(const std::string& args) {
  return voxel::test::run_command(std::string(VOXEL_BINARY) + " " + args);
}

// 25 frames at 24 fps (a video rate) over a periodic classic map pair.
const char* kSpec = R"({"fps": 24, "render": {"width": 160, "height": 100, "quality": "fast", "distance": 600},
    "keyframes": [{"t": 0, "x": 100, "y": 100, "alt": 200, "heading": 0, "pitch": -5},
                  {"t": 1, "x": 100, "y": -100, "alt": 250, "heading": 40, "pitch": -15}]})";

void expect_every_pose(const json& frames_json, int count, int first_kept, int last_kept) {
  const json& frames = frames_json["frames"];
  ASSERT_EQ(frames.size(), std::size_t(count));
  for (int k = 0; k < count; ++k) {
    SCOPED_TRACE("frame " + std::to_string(k));
    const json& f = frames[k];
    EXPECT_EQ(f["index"], k);
    EXPECT_EQ(f["file"].is_null(), k < first_kept || k > last_kept) << f["file"];
    ASSERT_TRUE(f["pose"].is_object() && f["pose"].contains("camera") && f["pose"].contains("voxel")) << f.dump();
    for (const char* key : {"x", "y", "heading", "pitch", "width", "height", "distance"})
      EXPECT_EQ(f["pose"]["camera"][key], f["camera"][key]) << key;
  }
}

}  // namespace

TEST(FlyoverPose, FramesJsonListsEveryFramesPoseWhetherOrNotItIsKept) {
  flyover_test::ScratchDir dir{"frames_pose"};
  flyover_test::write_wave_dataset(dir.path);
  const std::string map = "--map " + (dir.path / "c.png").string() + ":" + (dir.path / "h.png").string();
  const fs::path spec = dir.path / "spec.json";
  std::ofstream(spec) << kSpec;

  // A range: frames 3-5 on disk, all 25 in frames.json.
  const fs::path out = dir.path / "range";
  auto [code, text] = run("flyover " + spec.string() + " " + map + " --out " + out.string() + " --frames 3-5 -q");
  ASSERT_EQ(code, 0) << text;
  expect_every_pose(json::parse(std::ifstream(out / "frames.json")), 25, 3, 5);

  // Frame 4's pose renders frame 4 again.
  const fs::path pose = dir.path / "frame4_pose.json";
  std::ofstream(pose) << json::parse(std::ifstream(out / "frames.json"))["frames"][4]["pose"].dump();
  std::tie(code, text) =
      run("render " + map + " --camera " + pose.string() + " --out " + (dir.path / "again.png").string());
  ASSERT_EQ(code, 0) << text;
  EXPECT_EQ(voxel::read_png_rgb((dir.path / "again.png").string()).rgb,
            voxel::read_png_rgb((out / "frame_00004.png").string()).rgb);

  // A video without PNG frames: no frame on disk, every pose in frames.json.
  if (!voxel::video_format_available(voxel::VideoFormat::mp4)) GTEST_SKIP() << "this FFmpeg cannot encode H.264";
  const fs::path video_out = dir.path / "video";
  std::tie(code, text) = run("flyover " + spec.string() + " " + map + " --out " + video_out.string() + " --video " +
                             (video_out / "v.mp4").string() + " -q");
  ASSERT_EQ(code, 0) << text;
  expect_every_pose(json::parse(std::ifstream(video_out / "frames.json")), 25, 25, -1);
}
