// Issue 29: every example spec in config/flyover runs on the shipped datasets (data/: RMNP with
// its Landsat drape, Longyearbyen), each planned whole and its first and last frames rendered at
// a small size; the demo's video is a real video rate (ffprobe).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "dataset_cache.hpp"
#include "flyover_test_util.hpp"
#include "support/run_command.hpp"
#include "voxel/core/error.hpp"
#include "voxel/flyover/flyover.hpp"
#include "voxel/ingest/georef.hpp"
#include "voxel/render/dataset.hpp"

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

std::string source(const std::string& path) { return std::string(VOXEL_SOURCE_DIR) + "/" + path; }

struct Shipped {
  std::string name, dir;
};

// The shipped DEMs ingested as scripts/demo.sh does (RMNP with its imagery).
const std::vector<Shipped>& shipped_datasets() {
  static const std::vector<Shipped> all = [] {
    std::vector<Shipped> v;
    v.push_back({"rmnp", flyover_test::cached_ingest("rmnp_demo", {.dem = source("data/rmnp_dem.tif"),
                                                                   .imagery = {source("data/rmnp_rgb.tif")}})});
    v.push_back({"longyearbyen",
                 flyover_test::cached_ingest("longyearbyen_demo", {.dem = source("data/longyearbyen_DEM_1995.tif")})});
    return v;
  }();
  return all;
}

// Which shipped datasets a spec is for: geographic specs name their region; specs in cells run
// on every dataset (their keyframes may lie off a bounded map).
std::set<std::string> datasets_for(const std::string& spec) {
  if (spec == "demo_rmnp.json" || spec == "orbit_rmnp.json") return {"rmnp"};
  if (spec == "longyearbyen_valley.json") return {"longyearbyen"};
  return {"rmnp", "longyearbyen"};
}

json read_spec(const fs::path& path) {
  std::ifstream in(path);
  return voxel::parse_flyover_json(std::string(std::istreambuf_iterator<char>(in), {}), path.string());
}

// Small frames keep the test fast; everything else is the spec's.
json small(json spec) {
  spec["render"]["width"] = 64;
  spec["render"]["height"] = 36;
  if (spec.contains("contact_sheet")) spec.erase("contact_sheet");
  return spec;
}

}  // namespace

TEST(FlyoverShippedSpecs, EveryExampleRunsOnTheShippedDatasets) {
  if (!fs::exists(source("data/rmnp_dem.tif"))) GTEST_SKIP() << "shipped data/ not found";
  std::map<std::string, std::shared_ptr<voxel::Terrain>> terrains;
  std::map<std::string, std::optional<voxel::GeoRef>> georefs;
  for (const auto& d : shipped_datasets()) {
    terrains[d.name] = voxel::open_dataset(d.dir, std::make_shared<voxel::TileCache>(std::uint64_t(64) << 20));
    georefs[d.name] = voxel::GeoRef::from_manifest(voxel::read_manifest(d.dir));
    ASSERT_TRUE(georefs[d.name].has_value()) << d.name;
  }
  int runs = 0;
  for (const auto& entry : fs::directory_iterator(source("config/flyover"))) {
    const std::string name = entry.path().filename().string();
    if (entry.path().extension() != ".json") continue;
    const json spec = small(read_spec(entry.path()));
    for (const auto& dataset : datasets_for(name)) {
      SCOPED_TRACE(name + " on " + dataset);
      try {
        const auto plan = voxel::plan_flyover(spec, *terrains[dataset], &*georefs[dataset]);
        ASSERT_GE(plan.frames.size(), 2u);
        for (int k : {0, int(plan.frames.size()) - 1}) {
          const auto out = voxel::render_flyover_frame(plan, *terrains[dataset], k, 1);
          EXPECT_EQ(out.image.width, 64);
          EXPECT_EQ(out.image.height, 36);
        }
        ++runs;
      } catch (const voxel::Error& e) {
        ADD_FAILURE() << e.what();
      }
    }
  }
  EXPECT_EQ(runs, 9) << "6 examples: 3 in cells on both datasets, 3 geographic on their own";
}

// The demo's flyover is a smooth video: at least 24 frames a second as ffprobe reads it.
TEST(FlyoverShippedSpecs, TheDemoVideoPlaysAtAtLeast24Fps) {
  if (!fs::exists(source("data/rmnp_dem.tif"))) GTEST_SKIP() << "shipped data/ not found";
  if (voxel::test::run_command("ffprobe -version").first != 0) GTEST_SKIP() << "ffprobe not installed";
  flyover_test::ScratchDir dir("demo_video");
  std::ofstream(dir.path / "demo.json") << small(read_spec(source("config/flyover/demo_rmnp.json"))).dump();
  const std::string rmnp = shipped_datasets().front().dir;
  const fs::path mp4 = dir.path / "fly" / "demo.mp4";
  auto [code, text] = voxel::test::run_command(std::string(VOXEL_BINARY) + " flyover " +
                                               (dir.path / "demo.json").string() + " --dataset " + rmnp + " --out " +
                                               (dir.path / "fly").string() + " --frames 0-5 --video " + mp4.string());
  ASSERT_EQ(code, 0) << text;
  std::tie(code, text) = voxel::test::run_command(
      "ffprobe -v error -select_streams v:0 -show_entries stream=avg_frame_rate -of csv=p=0 '" + mp4.string() + "'");
  ASSERT_EQ(code, 0) << text;
  const auto slash = text.find('/');
  ASSERT_NE(slash, std::string::npos) << text;
  const double rate = std::stod(text.substr(0, slash)) / std::stod(text.substr(slash + 1));
  EXPECT_GE(rate, 24) << text;
  EXPECT_LE(rate, 60) << text;
}
