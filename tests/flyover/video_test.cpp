// Flyover videos checked with the real ffprobe/ffmpeg: frame count, size and rate as ffprobe
// reports them, pictures that decode to the frames that went in, and `voxel flyover --video`
// with a frame range giving exactly those frames.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "flyover_test_util.hpp"
#include "support/run_command.hpp"
#include "voxel/codec/png.hpp"
#include "voxel/core/error.hpp"
#include "voxel/flyover/flyover.hpp"
#include "voxel/flyover/video.hpp"
#include "voxel/render/png.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::pair<int, std::string> sh(const std::string& command) { return voxel::test::run_command(command); }

bool have_ffprobe() { return sh("ffprobe -version").first == 0 && sh("ffmpeg -version").first == 0; }

struct Probe {
  int frames = -1, width = -1, height = -1;
  double rate = -1;
  std::string codec;
};

Probe probe(const std::string& file) {
  auto [code, text] =
      sh("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
         "stream=codec_name,width,height,r_frame_rate,avg_frame_rate,nb_read_frames -of json '" +
         file + "'");
  Probe p;
  if (code != 0) return p;
  const json j = json::parse(text.substr(text.find('{')));
  const json& s = j["streams"][0];
  p.frames = std::stoi(s["nb_read_frames"].get<std::string>());
  p.width = s["width"].get<int>();
  p.height = s["height"].get<int>();
  p.codec = s["codec_name"].get<std::string>();
  const std::string r = s["avg_frame_rate"].get<std::string>() != "0/0" ? s["avg_frame_rate"].get<std::string>()
                                                                        : s["r_frame_rate"].get<std::string>();
  p.rate = std::stod(r.substr(0, r.find('/'))) / std::stod(r.substr(r.find('/') + 1));
  return p;
}

// Frame k: a colour ramp moving right by 4 pixels per frame over a dark band, so frames differ.
voxel::Image test_frame(int w, int h, int k) {
  voxel::Image im(w, h);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      auto* p = im.pixel(c, r);
      p[0] = std::uint8_t((c * 2 + k * 8) % 256);
      p[1] = std::uint8_t(r * 255 / (h - 1));
      p[2] = r < h / 2 ? 200 : 40;
    }
  return im;
}

double mean_abs_diff(const voxel::Image& a, const voxel::Image& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.rgb.size(); ++i) s += std::abs(int(a.rgb[i]) - int(b.rgb[i]));
  return s / double(a.rgb.size());
}

class Video : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override {
    ASSERT_TRUE(have_ffprobe()) << "ffprobe/ffmpeg are not installed (scripts/deps.sh installs ffmpeg)";
  }
  flyover_test::ScratchDir dir{std::string("video_") + GetParam()};
};

}  // namespace

TEST_P(Video, FfprobeReportsTheFrameCountSizeAndRateAndFramesDecodeToWhatWentIn) {
  const auto format = *voxel::video_format_from_name(GetParam());
  if (!voxel::video_format_available(format)) GTEST_SKIP() << GetParam() << " encoder not in this FFmpeg";
  const std::string file = (dir.path / (std::string("v.") + GetParam())).string();
  const int w = 160, h = 90, n = 13;
  {
    voxel::VideoEncoder v({format, w, h, 10, 0}, file);
    for (int k = 0; k < n; ++k) v.add(test_frame(w, h, k));
    v.finish();
    EXPECT_EQ(v.frames(), n);
  }
  const Probe p = probe(file);
  EXPECT_EQ(p.frames, n);
  EXPECT_EQ(p.width, w);
  EXPECT_EQ(p.height, h);
  EXPECT_NEAR(p.rate, 10, 1e-6);
  // Frame 6 decoded: lossy, so compared by mean error (measured: H.264 crf 20 ~1, VP9 crf 32 ~2,
  // GIF median cut ~2 levels of 255); a wrong frame (5 or 7) differs by ~7 levels in red alone.
  const std::string png = (dir.path / "f6.png").string();
  auto [code, text] = sh("ffmpeg -v error -i '" + file + "' -vf 'select=eq(n\\,6)' -frames:v 1 -y '" + png + "'");
  ASSERT_EQ(code, 0) << text;
  const voxel::Image decoded = voxel::read_png_rgb(png);
  const double err6 = mean_abs_diff(decoded, test_frame(w, h, 6));
  EXPECT_LT(err6, 4.0);
  EXPECT_LT(err6, mean_abs_diff(decoded, test_frame(w, h, 7)));
}

TEST_P(Video, AStreamedVideoToASinkHasTheSameFrames) {
  const auto format = *voxel::video_format_from_name(GetParam());
  if (!voxel::video_format_available(format)) GTEST_SKIP() << GetParam() << " encoder not in this FFmpeg";
  const std::string file = (dir.path / (std::string("s.") + GetParam())).string();
  {
    std::ofstream out(file, std::ios::binary);
    voxel::VideoEncoder v({format, 64, 48, 25, 0}, [&](const void* d, std::size_t n) {
      out.write(static_cast<const char*>(d), std::streamsize(n));
      return bool(out);
    });
    for (int k = 0; k < 7; ++k) v.add(test_frame(64, 48, k));
    v.finish();
  }
  const Probe p = probe(file);
  EXPECT_EQ(p.frames, 7);
  EXPECT_EQ(p.width, 64);
  EXPECT_NEAR(p.rate, 25, 0.5);  // GIF: 4 cs per frame is exactly 25 fps
}

TEST_P(Video, ASinkThatStopsAbortsWithAnError) {
  const auto format = *voxel::video_format_from_name(GetParam());
  if (!voxel::video_format_available(format)) GTEST_SKIP();
  std::size_t seen = 0;
  auto run = [&] {
    voxel::VideoEncoder v({format, 64, 48, 25, 0}, [&](const void*, std::size_t n) {
      seen += n;
      return seen < 200;
    });
    for (int k = 0; k < 40; ++k) v.add(test_frame(64, 48, k));
    v.finish();
  };
  EXPECT_THROW(run(), voxel::Error);
}

INSTANTIATE_TEST_SUITE_P(Formats, Video, ::testing::Values("mp4", "webm", "gif"));

TEST(VideoFormat, OddSizesAndBadNamesAreHandled) {
  EXPECT_EQ(voxel::video_format_for_path("a/B.MP4", "--video"), voxel::VideoFormat::mp4);
  EXPECT_EQ(voxel::video_format_for_path("x.webm", "--video"), voxel::VideoFormat::webm);
  try {
    voxel::video_format_for_path("x.avi", "--video");
    FAIL() << "x.avi accepted";
  } catch (const voxel::Error& e) {
    EXPECT_EQ(e.subject(), "--video");
  }
  ASSERT_TRUE(have_ffprobe()) << "ffprobe/ffmpeg are not installed (scripts/deps.sh installs ffmpeg)";
  if (!voxel::video_format_available(voxel::VideoFormat::mp4)) GTEST_SKIP() << "no H.264 encoder in this FFmpeg";
  // H.264 4:2:0 cannot code an odd side: the encoder switches to 4:4:4, the size stays.
  flyover_test::ScratchDir dir("video_odd");
  const std::string file = (dir.path / "odd.mp4").string();
  voxel::VideoEncoder v({voxel::VideoFormat::mp4, 65, 33, 12, 0}, file);
  for (int k = 0; k < 3; ++k) v.add(test_frame(65, 33, k));
  v.finish();
  const Probe p = probe(file);
  EXPECT_EQ(p.width, 65);
  EXPECT_EQ(p.height, 33);
  EXPECT_EQ(p.frames, 3);
}

namespace {

// A small classic map pair and a 2 s spec at 24 fps (49 frames), and the voxel command line for them.
class VideoCli : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(have_ffprobe()) << "ffprobe/ffmpeg are not installed (scripts/deps.sh installs ffmpeg)";
    flyover_test::write_wave_map_pair(dir.path);
    std::ofstream(dir.path / "s.json")
        << R"({"fps": 24, "render": {"width": 96, "height": 60, "quality": "fast", "distance": 400},
      "keyframes": [{"t": 0, "x": 100, "y": 100, "alt": 200, "heading": 0, "pitch": 0},
                    {"t": 2, "x": 100, "y": -100, "alt": 200, "heading": 0, "pitch": 0}]})";
    base = std::string(VOXEL_BINARY) + " flyover " + (dir.path / "s.json").string() + " --map " +
           (dir.path / "c.png").string() + ":" + (dir.path / "h.png").string();
  }
  flyover_test::ScratchDir dir{"video_cli"};
  std::string base;
};

}  // namespace

TEST_F(VideoCli, AFrameRangeGivesAVideoOfExactlyThoseFramesAndPngsOnlyWhenAsked) {
  const fs::path out = dir.path / "out", mp4 = dir.path / "range.mp4";
  auto [code, text] = sh(base + " --out " + out.string() + " --frames 4-11 --video " + mp4.string());
  ASSERT_EQ(code, 0) << text;
  Probe p = probe(mp4.string());
  EXPECT_EQ(p.frames, 8);
  EXPECT_EQ(p.width, 96);
  EXPECT_EQ(p.height, 60);
  EXPECT_NEAR(p.rate, 24, 1e-6);
  EXPECT_FALSE(fs::exists(out / "frame_00004.png")) << "PNG frames without --frames-png";
  // With --frames-png: the PNGs too, and a rerun keeps them (resume) and still encodes every frame.
  const fs::path gif = dir.path / "range.gif";
  std::tie(code, text) = sh(base + " --out " + out.string() + " --frames 4-11 --frames-png --video " + gif.string());
  ASSERT_EQ(code, 0) << text;
  EXPECT_TRUE(fs::exists(out / "frame_00004.png"));
  EXPECT_TRUE(fs::exists(out / "frame_00011.png"));
  EXPECT_FALSE(fs::exists(out / "frame_00012.png"));
  std::tie(code, text) = sh(base + " --out " + out.string() + " --frames 4-11 --frames-png --video " + gif.string());
  ASSERT_EQ(code, 0) << text;
  EXPECT_NE(text.find("kept 8"), std::string::npos) << text;
  EXPECT_EQ(probe(gif.string()).frames, 8);
  // A bad extension is bad input (2), before anything renders.
  std::tie(code, text) = sh(base + " --out " + (dir.path / "bad").string() + " --video x.avi");
  EXPECT_EQ(code, 2) << text;
  EXPECT_NE(text.find("--video"), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(dir.path / "bad"));
}

TEST_F(VideoCli, ProgressJsonGivesOneLinePerFrameAndQuietPrintsNothing) {
  auto [code, text] = sh(base + " --out " + (dir.path / "j").string() + " --frames 0-2 --progress json");
  ASSERT_EQ(code, 0) << text;
  int lines = 0;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] == '{') {
      const json j = json::parse(line);
      EXPECT_EQ(j["event"], "progress");
      EXPECT_EQ(j["total"], 3);
      ++lines;
    }
  EXPECT_EQ(lines, 3) << text;
  std::tie(code, text) = sh(base + " --out " + (dir.path / "q").string() + " --frames 0-2 -q");
  EXPECT_EQ(code, 0);
  EXPECT_EQ(text, "") << "-q prints nothing";
}

// Issue 29: `--out fly --video fly/orbit.mp4` makes the video's folder (it is made before --out's).
TEST_F(VideoCli, TheVideosFolderIsMade) {
  const fs::path out = dir.path / "fly", mp4 = out / "deeper" / "orbit.mp4";
  auto [code, text] = sh(base + " --out " + out.string() + " --frames 0-2 --video " + mp4.string());
  ASSERT_EQ(code, 0) << text;
  EXPECT_EQ(probe(mp4.string()).frames, 3);
}

// A video plays at a standard rate: a spec's fps below 24 (a slideshow) is refused for a video
// (exit 2, naming /fps, nothing rendered); a spec of frame_count alone is encoded at 30 fps.
TEST_F(VideoCli, VideosPlayAtAStandardRate) {
  std::ofstream(dir.path / "slow.json")
      << R"({"fps": 10, "render": {"width": 96, "height": 60, "quality": "fast", "distance": 400},
      "keyframes": [{"t": 0, "x": 100, "y": 100, "alt": 200}, {"t": 2, "x": 100, "y": -100, "alt": 200}]})";
  const std::string map = " --map " + (dir.path / "c.png").string() + ":" + (dir.path / "h.png").string();
  auto [code, text] = sh(std::string(VOXEL_BINARY) + " flyover " + (dir.path / "slow.json").string() + map + " --out " +
                         (dir.path / "slow").string() + " --video " + (dir.path / "slow.mp4").string());
  EXPECT_EQ(code, 2) << text;
  EXPECT_NE(text.find("/fps"), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(dir.path / "slow.mp4"));
  std::ofstream(dir.path / "count.json")
      << R"({"frame_count": 6, "render": {"width": 96, "height": 60, "quality": "fast", "distance": 400},
      "keyframes": [{"t": 0, "x": 100, "y": 100, "alt": 200}, {"t": 12, "x": 100, "y": -100, "alt": 200}]})";
  const fs::path mp4 = dir.path / "count.mp4";
  std::tie(code, text) = sh(std::string(VOXEL_BINARY) + " flyover " + (dir.path / "count.json").string() + map +
                            " --out " + (dir.path / "count").string() + " --video " + mp4.string());
  ASSERT_EQ(code, 0) << text;
  const Probe p = probe(mp4.string());
  EXPECT_EQ(p.frames, 6);
  EXPECT_NEAR(p.rate, voxel::kStandardVideoFps, 1e-6);
}
