// Frames on disk and in a ZIP: frame k is the same image alone or in the whole run, the ZIP is
// valid for `unzip -t` and holds the expected names, reruns render only what is missing.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <cstdio>
#include <fstream>
#include <set>

#include "flyover_test_util.hpp"
#include "support/run_command.hpp"
#include "voxel/core/error.hpp"
#include "voxel/flyover/flyover.hpp"
#include "voxel/render/png.hpp"

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

json spec_of(int frames_per_second) {
  return {{"fps", frames_per_second},
          {"render", {{"width", 64}, {"height", 40}, {"quality", "fast"}, {"fov", 80}, {"distance", 200}}},
          {"contact_sheet", {{"count", 4}, {"columns", 2}, {"thumb_width", 32}}},
          {"heading", "path"},
          {"keyframes", json::array({{{"t", 0}, {"x", 20}, {"y", 30}, {"alt", 500}, {"pitch", -10}},
                                     {{"t", 1}, {"x", 90}, {"y", 60}, {"alt", 450}, {"pitch", -20}},
                                     {{"t", 2}, {"x", 40}, {"y", 120}, {"alt", 520}, {"pitch", -5}}})}};
}

std::pair<int, std::string> run(const std::string& cmd) { return voxel::test::run_command(cmd); }

class Output : public ::testing::Test {
 protected:
  std::shared_ptr<voxel::Terrain> terrain = flyover_test::rough_terrain(128, 128, true, 11);
};

}  // namespace

TEST_F(Output, ZipIsValidAndHoldsTheExpectedNames) {
  const auto plan = voxel::plan_flyover(spec_of(4), *terrain, nullptr);
  ASSERT_EQ(plan.frames.size(), 9u);
  flyover_test::ScratchDir dir("zip");
  const fs::path zip = dir.path / "frames.zip";
  {
    std::ofstream out(zip, std::ios::binary);
    voxel::write_flyover_zip(plan, *terrain, {2, 5}, [&](const void* d, std::size_t n) {
      out.write(static_cast<const char*>(d), std::streamsize(n));
      return bool(out);
    });
  }
  const auto [test_status, test_out] = run("unzip -t " + zip.string());
  EXPECT_EQ(test_status, 0) << test_out;
  EXPECT_NE(test_out.find("No errors detected"), std::string::npos) << test_out;
  const auto [list_status, names] = run("unzip -Z1 " + zip.string());
  EXPECT_EQ(list_status, 0);
  EXPECT_EQ(names, "frame_00002.png\nframe_00003.png\nframe_00004.png\nframe_00005.png\nframes.json\n");
  // frames.json inside names the same frames with their cameras
  const auto [cat_status, text] = run("unzip -p " + zip.string() + " frames.json");
  ASSERT_EQ(cat_status, 0);
  const json fj = json::parse(text);
  ASSERT_EQ(fj["frames"].size(), 4u);
  EXPECT_EQ(fj["frames"][0]["file"], "frame_00002.png");
  EXPECT_EQ(fj["frame_count"], 9);
  EXPECT_DOUBLE_EQ(fj["frames"][1]["camera"]["x"].get<double>(), plan.frames[3].camera.x);
  // a frame in the ZIP is the frame rendered alone
  const auto [x, png] = run("unzip -p " + zip.string() + " frame_00004.png > " + (dir.path / "z4.png").string());
  ASSERT_EQ(x, 0) << png;
  const voxel::Image from_zip = voxel::read_png_rgb((dir.path / "z4.png").string());
  EXPECT_EQ(from_zip.rgb, voxel::render_flyover_frame(plan, *terrain, 4).image.rgb);
}

TEST_F(Output, ZipStopsWhenTheSinkGivesUp) {
  const auto plan = voxel::plan_flyover(spec_of(4), *terrain, nullptr);
  int calls = 0;
  try {
    // the small frames fit one 64 KiB block: the first write is the first the sink sees
    voxel::write_flyover_zip(plan, *terrain, {}, [&](const void*, std::size_t) { return ++calls > 1; });
    FAIL() << "no error";
  } catch (const voxel::Error& e) {
    EXPECT_EQ(e.subject(), "zip");
  }
  EXPECT_EQ(calls, 1);
  EXPECT_THROW(voxel::write_flyover_zip(plan, *terrain, {3, 99}, [](const void*, std::size_t) { return true; }),
               voxel::Error);
}

TEST_F(Output, ASinkThatGivesUpMidStreamIsNeverCalledAgain) {
  // Big frames (several 64 KiB blocks each): the sink refuses the first block of data. Freeing the
  // writer then closes it (its buffers freed: no failed writer, see zip.cpp) without a byte more.
  json spec = spec_of(3);
  spec["render"]["width"] = 320;
  spec["render"]["height"] = 240;
  spec["png_level"] = 0;
  const auto plan = voxel::plan_flyover(spec, *terrain, nullptr);
  int data_calls = 0, calls_after_refusal = 0;
  bool refused = false;
  try {
    voxel::write_flyover_zip(plan, *terrain, {}, [&](const void*, std::size_t size) {
      if (refused) ++calls_after_refusal;
      if (size == 0) return true;  // the probes before each frame
      ++data_calls;
      refused = true;
      return false;
    });
    FAIL() << "no error";
  } catch (const voxel::Error& e) {
    EXPECT_EQ(e.subject(), "zip");
    EXPECT_NE(std::string(e.what()).find("aborted by the sink"), std::string::npos) << e.what();
  }
  EXPECT_EQ(data_calls, 1);
  EXPECT_EQ(calls_after_refusal, 0);
}

TEST_F(Output, FrameKIsTheSameAloneOrInTheWholeRun) {
  const auto plan = voxel::plan_flyover(spec_of(4), *terrain, nullptr);
  flyover_test::ScratchDir whole("whole"), alone("alone");
  voxel::FlyoverRunOptions all;
  all.out_dir = whole.str();
  const auto r = voxel::run_flyover_to_dir(plan, *terrain, all);
  EXPECT_EQ(r.rendered, 9);
  voxel::FlyoverRunOptions one;
  one.out_dir = alone.str();
  one.range = voxel::parse_frame_range("5-5", int(plan.frames.size()));
  one.threads = 1;  // a different thread count must not change the image either
  const auto r1 = voxel::run_flyover_to_dir(plan, *terrain, one);
  EXPECT_EQ(r1.rendered, 1);
  EXPECT_FALSE(fs::exists(alone.path / "frame_00004.png"));
  const auto a = voxel::read_png_rgb((whole.path / "frame_00005.png").string());
  const auto b = voxel::read_png_rgb((alone.path / "frame_00005.png").string());
  EXPECT_EQ(a.width, 64);
  EXPECT_EQ(a.rgb, b.rgb);
  // and a frame is not just sky: the camera looks down on the terrain
  std::set<std::uint32_t> colours;
  for (std::size_t i = 0; i < a.rgb.size(); i += 3) colours.insert(a.rgb[i] << 16 | a.rgb[i + 1] << 8 | a.rgb[i + 2]);
  EXPECT_GT(colours.size(), 20u);
}

TEST_F(Output, RerunRendersOnlyMissingOrChangedFrames) {
  auto plan = voxel::plan_flyover(spec_of(4), *terrain, nullptr);
  flyover_test::ScratchDir dir("resume");
  voxel::FlyoverRunOptions o;
  o.out_dir = dir.str();
  o.range = {0, 3};
  EXPECT_EQ(voxel::run_flyover_to_dir(plan, *terrain, o).rendered, 4);
  o.range = {};
  auto r = voxel::run_flyover_to_dir(plan, *terrain, o);
  EXPECT_EQ(r.kept, 4);
  EXPECT_EQ(r.rendered, 5);
  r = voxel::run_flyover_to_dir(plan, *terrain, o);
  EXPECT_EQ(r.kept, 9);
  EXPECT_EQ(r.rendered, 0);
  fs::remove(dir.path / "frame_00006.png");
  r = voxel::run_flyover_to_dir(plan, *terrain, o);
  EXPECT_EQ(r.rendered, 1);
  // different render settings: nothing on disk is this plan's
  json s = spec_of(4);
  s["render"]["fov"] = 70;
  plan = voxel::plan_flyover(s, *terrain, nullptr);
  r = voxel::run_flyover_to_dir(plan, *terrain, o);
  EXPECT_EQ(r.rendered, 9);

  // frames.json: every frame with its camera, render time and hash
  const json fj = json::parse(std::ifstream(dir.path / "frames.json"));
  ASSERT_EQ(fj["frames"].size(), 9u);
  EXPECT_EQ(fj["settings_hash"], plan.settings_hash);
  for (int k = 0; k < 9; ++k) {
    const auto& f = fj["frames"][k];
    EXPECT_EQ(f["index"], k);
    EXPECT_EQ(f["file"], voxel::flyover_frame_name(k));
    EXPECT_DOUBLE_EQ(f["t"].get<double>(), k / 4.0);
    EXPECT_TRUE(f["render_ms"].is_number());
    EXPECT_EQ(f["hash"], plan.frames[k].hash);
    EXPECT_DOUBLE_EQ(f["camera"]["fov"].get<double>(), 70);
  }
}

TEST_F(Output, AnInterruptedRunKeepsTheFramesItFinished) {
  const auto plan = voxel::plan_flyover(spec_of(4), *terrain, nullptr);
  flyover_test::ScratchDir dir("interrupt");
  voxel::FlyoverRunOptions o;
  o.out_dir = dir.str();
  o.on_frame = [](int done, int, bool) {
    if (done == 3) throw std::runtime_error("interrupted");
  };
  EXPECT_THROW(voxel::run_flyover_to_dir(plan, *terrain, o), std::runtime_error);
  EXPECT_FALSE(fs::exists(dir.path / "frames.json"));  // the run never reached its end
  o.on_frame = {};
  const auto r = voxel::run_flyover_to_dir(plan, *terrain, o);
  EXPECT_EQ(r.kept, 3);
  EXPECT_EQ(r.rendered, 6);
  EXPECT_FALSE(fs::exists(dir.path / ".flyover-progress.jsonl"));
}

TEST_F(Output, ContactSheetShowsTheChosenNumberOfFrames) {
  const auto plan = voxel::plan_flyover(spec_of(4), *terrain, nullptr);
  flyover_test::ScratchDir dir("contact");
  voxel::FlyoverRunOptions o;
  o.out_dir = dir.str();
  const auto r = voxel::run_flyover_to_dir(plan, *terrain, o);
  ASSERT_FALSE(r.contact_sheet_path.empty());
  const auto h = voxel::read_png_header(r.contact_sheet_path);
  // 2 columns x 2 rows of 32 x 20 thumbnails with 4-pixel gutters
  EXPECT_EQ(h.width, 4 + 2 * (32 + 4));
  EXPECT_EQ(h.height, 4 + 2 * (20 + 4));
  EXPECT_EQ(voxel::contact_sheet_frames({0, 8}, 4), (std::vector<int>{0, 3, 5, 8}));
  EXPECT_EQ(voxel::contact_sheet_frames({2, 3}, 4), (std::vector<int>{2, 3}));
  // a thumbnail is the area mean of its frame: compare one thumbnail pixel with the frame
  const auto sheet = voxel::read_png_rgb(r.contact_sheet_path);
  const auto frame0 = voxel::read_png_rgb((dir.path / "frame_00000.png").string());
  double sum = 0;
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 2; ++x) sum += frame0.pixel(x, y)[1];
  EXPECT_NEAR(sheet.pixel(4, 4)[1], sum / 4, 1.0);
}

TEST_F(Output, AnOutputPathThatIsAFileIsAClearError) {
  const auto plan = voxel::plan_flyover(spec_of(4), *terrain, nullptr);
  flyover_test::ScratchDir dir("outfile");
  std::ofstream(dir.path / "file") << "x";
  voxel::FlyoverRunOptions o;
  o.out_dir = (dir.path / "file").string();
  try {
    voxel::run_flyover_to_dir(plan, *terrain, o);
    FAIL() << "no error";
  } catch (const voxel::Error& e) {
    EXPECT_EQ(e.subject(), "--out");
  }
}
