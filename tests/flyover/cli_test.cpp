// `voxel flyover` as users call it: the fixed interface, exit codes, and that bad input stops
// before any frame is written.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "flyover_test_util.hpp"
#include "support/run_command.hpp"
#include "voxel/codec/png.hpp"
#include "voxel/render/png.hpp"
#include "wave_dataset.hpp"

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

std::pair<int, std::string> run(const std::string& args) {
  return voxel::test::run_command(std::string(VOXEL_BINARY) + " " + args);
}

std::string smallest_spec() {
  return R"({"fps": 10, "render": {"width": 320, "height": 200, "quality": "fast", "fov": 90, "distance": 800},
    "keyframes": [{"t": 0, "x": 100, "y": 100, "alt": 200, "heading": 0, "pitch": 0},
                  {"t": 2, "x": 100, "y": -100, "alt": 200, "heading": 0, "pitch": 0}]})";
}

int count_frames(const fs::path& dir) {
  int n = 0;
  if (!fs::exists(dir)) return 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.path().filename().string().rfind("frame_", 0) == 0;
  return n;
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    // A classic map pair (periodic) and a small non-periodic dataset, both generated.
    const fs::path ds = flyover_test::write_wave_dataset(dir.path);
    map = "--map " + (dir.path / "c.png").string() + ":" + (dir.path / "h.png").string();
    dataset = "--dataset " + ds.string();
  }

  std::string spec_file(const std::string& name, const std::string& text) {
    const fs::path p = dir.path / name;
    std::ofstream(p) << text;
    return p.string();
  }

  flyover_test::ScratchDir dir{"cli"};
  std::string map, dataset;
};

}  // namespace

TEST_F(Cli, TheSmallestSpecRendersNumberedFramesAndFramesJson) {
  const auto spec = spec_file("min.json", smallest_spec());
  const fs::path out = dir.path / "out";
  auto [code, text] = run("flyover " + spec + " " + map + " --out " + out.string());
  ASSERT_EQ(code, 0) << text;
  EXPECT_EQ(count_frames(out), 21);
  EXPECT_TRUE(fs::exists(out / "frame_00000.png"));
  EXPECT_TRUE(fs::exists(out / "frame_00020.png"));
  EXPECT_TRUE(fs::exists(out / "contact.png"));
  const json fj = json::parse(std::ifstream(out / "frames.json"));
  EXPECT_EQ(fj["frames"].size(), 21u);
  EXPECT_EQ(voxel::read_png_header((out / "frame_00007.png").string()).width, 320);
  EXPECT_EQ(text.find('\r'), std::string::npos) << "progress bar drawn into a pipe";
  // a rerun keeps everything
  std::tie(code, text) = run("flyover " + spec + " " + map + " --out " + out.string());
  ASSERT_EQ(code, 0) << text;
  EXPECT_NE(text.find("rendered 0, kept 21"), std::string::npos) << text;
}

TEST_F(Cli, FrameRangeRendersOnlyThoseFrames) {
  const auto spec = spec_file("min.json", smallest_spec());
  const fs::path out = dir.path / "range";
  auto [code, text] = run("flyover " + spec + " " + map + " --out " + out.string() + " --frames 3-5");
  ASSERT_EQ(code, 0) << text;
  EXPECT_EQ(count_frames(out), 3);
  EXPECT_TRUE(fs::exists(out / "frame_00003.png"));
  EXPECT_TRUE(fs::exists(out / "frame_00005.png"));
  std::tie(code, text) = run("flyover " + spec + " " + map + " --out " + out.string() + " --frames 20-21");
  EXPECT_EQ(code, 2) << text;
  EXPECT_NE(text.find("frames"), std::string::npos) << text;
}

TEST_F(Cli, BadInputExitsWithCode2NamingTheFieldBeforeAnyFrame) {
  struct Case {
    const char* name;
    std::string spec;
    const char* pointer;
    bool on_dataset;
  };
  json two = json::parse(smallest_spec());
  json one = two;
  one["keyframes"].erase(1);
  json times = two;
  times["keyframes"][1]["t"] = 0;
  json interp = two;
  interp["interpolation"] = "bezier";
  json many = two;
  many["fps"] = 6000;
  json on_map = two;
  on_map["keyframes"][1]["y"] = 50;
  json off_map = on_map;
  off_map["keyframes"][0]["x"] = 500;
  const Case cases[] = {
      {"notjson", "{\"fps\": 10, keyframes: []}", "notjson.json", false},
      {"one", one.dump(), "/keyframes", false},
      {"times", times.dump(), "/keyframes/1/t", false},
      {"interp", interp.dump(), "/interpolation", false},
      {"many", many.dump(), "/fps", false},
  };
  for (const auto& c : cases) {
    const auto spec = spec_file(std::string(c.name) + ".json", c.spec);
    const fs::path out = dir.path / (std::string("bad_") + c.name);
    auto [code, text] = run("flyover " + spec + " " + (c.on_dataset ? dataset : map) + " --out " + out.string());
    EXPECT_EQ(code, 2) << c.name << ": " << text;
    EXPECT_NE(text.find(c.pointer), std::string::npos) << c.name << ": " << text;
    EXPECT_EQ(count_frames(out), 0) << c.name;
  }
  // the same on-map spec works on the bounded dataset, and so does one starting off the map (as
  // `voxel render` takes a camera off the map)
  for (const auto& [name, s] : {std::pair{"onmap", on_map}, std::pair{"offmap", off_map}}) {
    const auto spec = spec_file(std::string(name) + ".json", s.dump());
    auto [code, text] =
        run("flyover " + spec + " " + dataset + " --out " + (dir.path / name).string() + " --frames 0-1");
    EXPECT_EQ(code, 0) << name << ": " << text;
    EXPECT_EQ(count_frames(dir.path / name), 2) << name;
  }
}

TEST_F(Cli, OptionsAreChecked) {
  const auto spec = spec_file("min.json", smallest_spec());
  auto [code, text] = run("flyover " + spec + " --out " + (dir.path / "x").string());
  EXPECT_EQ(code, 2) << text;  // neither --dataset nor --map
  std::tie(code, text) = run("flyover " + spec + " " + map + " " + dataset + " --out " + (dir.path / "x").string());
  EXPECT_NE(code, 0) << text;  // both
  std::tie(code, text) = run("flyover " + spec + " " + map);
  EXPECT_NE(code, 0) << text;  // no --out
  std::tie(code, text) =
      run("flyover " + (dir.path / "missing.json").string() + " " + map + " --out " + (dir.path / "x").string());
  EXPECT_EQ(code, 2) << text;
  EXPECT_NE(text.find("missing.json"), std::string::npos) << text;
  std::tie(code, text) =
      run("flyover " + spec + " " + map + " --out " + (dir.path / "x").string() + " --max-frames 20");
  EXPECT_EQ(code, 2) << text;  // 21 frames
}

// README's --progress json lines (between its progress-json markers) are what the commands print:
// the same keys for `voxel flyover` (per frame) and `voxel ingest` (per stage).
TEST_F(Cli, ReadmeProgressJsonIsWhatIsPrinted) {
  std::ifstream readme(std::string(VOXEL_SOURCE_DIR) + "/README.md");
  const std::string text((std::istreambuf_iterator<char>(readme)), {});
  const auto b = text.find("<!-- progress-json:begin -->"), e = text.find("<!-- progress-json:end -->");
  ASSERT_NE(b, std::string::npos);
  ASSERT_NE(e, std::string::npos);
  std::vector<std::vector<std::string>> documented;
  std::istringstream block(text.substr(b, e - b));
  for (std::string line; std::getline(block, line);)
    if (!line.empty() && line[0] == '{') {
      std::vector<std::string> keys;
      const json j = json::parse(line);  // kept: items() refers to it
      for (const auto& [k, v] : j.items()) keys.push_back(k);
      documented.push_back(keys);
    }
  ASSERT_EQ(documented.size(), 2u);
  // nlohmann::json keeps keys sorted: the lists compare as sets of names.
  auto keys_of = [](const std::string& output, const char* must_have) {
    std::vector<std::vector<std::string>> out;
    std::istringstream in(output);
    for (std::string line; std::getline(in, line);)
      if (!line.empty() && line[0] == '{' && line.find(must_have) != std::string::npos) {
        std::vector<std::string> keys;
        const json j = json::parse(line);
        for (const auto& [k, v] : j.items()) keys.push_back(k);
        out.push_back(keys);
      }
    return out;
  };
  const auto spec = spec_file("progress.json", smallest_spec());
  auto [code, output] =
      run("flyover " + spec + " " + map + " --out " + (dir.path / "p").string() + " --frames 0-2 --progress json");
  ASSERT_EQ(code, 0) << output;
  const auto frames = keys_of(output, "\"done\"");
  ASSERT_EQ(frames.size(), 3u) << output;
  for (const auto& k : frames) EXPECT_EQ(k, documented[0]) << output;
  std::tie(code, output) = run("ingest " + std::string(VOXEL_SOURCE_DIR) + "/data/rmnp_dem.tif --out " +
                               (dir.path / "ingested").string() + " --progress json");
  ASSERT_EQ(code, 0) << output;
  const auto stages = keys_of(output, "\"stage\"");
  ASSERT_GE(stages.size(), 2u) << output;
  for (const auto& k : stages) EXPECT_EQ(k, documented[1]) << output;
}

// Issue 29, CLI habits: a mistyped flag or subcommand is a usage error (2) that names the nearest
// one; an existing output folder is found before any work and is bad usage too (README's table).
TEST_F(Cli, UsageMistakesSuggestTheNearestNameAndExit2) {
  auto [code, text] = run("render --datset x --out y.png");
  EXPECT_EQ(code, 2) << text;
  EXPECT_NE(text.find("did you mean --dataset?"), std::string::npos) << text;
  std::tie(code, text) = run("rendr --dataset x");
  EXPECT_EQ(code, 2) << text;
  EXPECT_NE(text.find("did you mean render?"), std::string::npos) << text;
  std::tie(code, text) = run("flyover x.json --map a:b --out o --frame 1-2");
  EXPECT_EQ(code, 2) << text;
  EXPECT_NE(text.find("did you mean --frames?"), std::string::npos) << text;
  std::tie(code, text) = run("render --zzzzzzzz 1");  // nothing near: no guess
  EXPECT_EQ(code, 2) << text;
  EXPECT_EQ(text.find("did you mean"), std::string::npos) << text;
  fs::create_directories(dir.path / "taken");
  std::tie(code, text) =
      run("ingest " + std::string(VOXEL_SOURCE_DIR) + "/data/rmnp_dem.tif --out " + (dir.path / "taken").string());
  EXPECT_EQ(code, 2) << text;
  EXPECT_NE(text.find("already exists"), std::string::npos) << text;
}
