// Partitioned ingest (docs/scale.md) through the real `voxel` executable: a plan, parts run out
// of order (one twice, as after a crash), a finish; the dataset equals the one-process ingest's
// byte for byte (sha256 of every file, the texel store's after its header) and its texel store
// serves a first view. Wrong steps are refused naming the option.
#include <sys/wait.h>

#include <fstream>
#include <sstream>

#include "partition_support.hpp"

namespace {

using namespace ingest_test;
using voxel::test::run_command;

const auto& q = quoted;

class Partition : public Scratch {
 protected:
  std::pair<int, std::string> voxel(const std::string& args) {
    return run_command("timeout 120 " + q(VOXEL_BINARY) + " ingest " + args);
  }
  std::string dem_with_voids() {
    const std::string out = path("voids.tif");
    write_dem_with_voids(out);
    return out;
  }
  // Plan, parts in the order given, finish; returns the dataset's file hashes.
  std::string in_parts(const std::string& args, const std::string& out, int n, const std::vector<int>& order) {
    const std::string common = args + " --out " + q(out) + " --parts " + std::to_string(n);
    auto [rc, text] = voxel(common + " --plan");
    EXPECT_EQ(rc, 0) << text;
    EXPECT_EQ(text, std::to_string(n) + "\n");
    for (int k : order) {
      auto [prc, ptext] = voxel(common + " --part " + std::to_string(k) + " -q");
      EXPECT_EQ(prc, 0) << ptext;
    }
    auto [frc, ftext] = voxel(common + " --finish -q");
    EXPECT_EQ(frc, 0) << ftext;
    EXPECT_FALSE(fs::exists(path("." + fs::path(out).filename().string() + ".parts")));
    expect_store_current(out);
    return file_hashes(out);
  }
};

TEST_F(Partition, PartsMakeTheOneProcessDatasetByteForByte) {
  SKIP_WITHOUT_SHARED(shared_geotiff("olinda_L7_ETMs.tif"));
  const std::string dem = dem_with_voids();
  const std::string args = q(dem) + " " + voids_imagery_shadows_options();
  auto [rc, text] = voxel(args + " --out " + q(path("whole")));
  ASSERT_EQ(rc, 0) << text;
  const std::string whole = file_hashes(path("whole"));
  const auto manifest = nlohmann::json::parse(std::ifstream(path("whole/manifest.json")));
  ASSERT_GT(manifest["elevation"]["voids_filled"].get<long>(), 0);    // the hole
  ASSERT_GT(manifest["elevation"]["nodata_samples"].get<long>(), 0);  // the bay and the big hole
  EXPECT_GT(std::count(whole.begin(), whole.end(), '\n'), 100);
  // Parts in reverse order with part 1 twice (a re-run after a crash); more parts than blocks of
  // rows (part 11 is empty).
  EXPECT_EQ(in_parts(args, path("three"), 3, {2, 1, 0, 1}), whole);
  EXPECT_EQ(in_parts(args, path("many"), 12, {11, 3, 0, 1, 2, 4, 5, 6, 7, 8, 9, 10}), whole);
}

TEST_F(Partition, AStepWithOtherOptionsIsRefusedNamingTheOption) {
  SKIP_WITHOUT_SHARED(shared_geotiff("longyearbyen_DEM_1995.tif"));
  const std::string dem = q(shared_geotiff("longyearbyen_DEM_1995.tif"));
  const std::string out = " --out " + q(path("lyb")) + " --parts 2";
  ASSERT_EQ(voxel(dem + out + " --plan").first, 0);
  auto [rc, text] = voxel(dem + out + " --part 0 --azimuth 200");
  EXPECT_EQ(rc, 2) << text;
  EXPECT_NE(text.find("--azimuth"), std::string::npos) << text;
  auto [rc2, text2] = voxel(dem + " --out " + q(path("lyb")) + " --parts 3 --part 0");
  EXPECT_EQ(rc2, 2) << text2;
  EXPECT_NE(text2.find("--parts"), std::string::npos) << text2;
  auto [rc3, text3] = voxel(dem + out + " --part 2");
  EXPECT_EQ(rc3, 2) << text3;
  EXPECT_NE(text3.find("--part"), std::string::npos) << text3;
  // The finish refuses while a part is missing, naming it, and commits nothing.
  ASSERT_EQ(voxel(dem + out + " --part 1").first, 0);
  auto [rc4, text4] = voxel(dem + out + " --finish");
  EXPECT_EQ(rc4, 2) << text4;
  EXPECT_NE(text4.find("parts 0 of 2"), std::string::npos) << text4;
  EXPECT_FALSE(fs::exists(path("lyb")));
  ASSERT_EQ(voxel(dem + out + " --part 0").first, 0);
  EXPECT_EQ(voxel(dem + out + " --finish").first, 0);
  EXPECT_TRUE(fs::exists(path("lyb/manifest.json")));
  // Steps without --parts, two steps at once, and a periodic map.
  EXPECT_EQ(voxel(dem + " --out " + q(path("x")) + " --plan").first, 2);
  EXPECT_EQ(voxel(dem + " --out " + q(path("x")) + " --parts 2 --plan --finish").first, 2);
  auto [rc5, text5] = voxel(dem + " --out " + q(path("x")) + " --parts 2 --plan --periodic");
  EXPECT_EQ(rc5, 2) << text5;
  EXPECT_NE(text5.find("--periodic"), std::string::npos) << text5;
}

}  // namespace
