// `voxel ingest --resolution dem|imagery|METRES` as users run it: the capped notice on stderr,
// bad values refused with exit 2 naming the flag and no dataset written.
#include <sys/wait.h>
#include <fstream>
#include <sstream>

#include "ingest_test_support.hpp"

namespace {

using namespace ingest_test;

std::string q(const std::string& p) { return "'" + p + "'"; }

class ResolutionCli : public Scratch {
 protected:
  struct Run {
    int status = -1;
    std::string err;
  };
  Run voxel(const std::string& args) {
    std::string cmd = q(VOXEL_BINARY);
    cmd.append(" ").append(args).append(" > /dev/null 2> ").append(q(path("stderr")));
    const int rc = std::system(cmd.c_str());
    std::ifstream in(path("stderr"));
    std::stringstream s;
    s << in.rdbuf();
    return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, s.str()};
  }
  // A 32 x 24 DEM of 40 m and imagery `k` times finer over it.
  std::string inputs(int k) {
    write_dem(path("dem.tif"), 32, 24, {400000, 40, 0, 6000000, 0, -40}, "EPSG:32632",
              [](int i, int j) { return 50 + 2 * i + j; });
    write_rgb(path("img.tif"), 32 * k, 24 * k, {400000, 40.0 / k, 0, 6000000, 0, -40.0 / k}, "EPSG:32632",
              [](int i, int) { return i % 2 ? 0xff0000u : 0x00ff00u; });
    std::string a = q(path("dem.tif"));
    return a.append(" --imagery ").append(q(path("img.tif")));
  }
};

TEST_F(ResolutionCli, CappedImageryPrintsANoticeAndWritesTheCappedGrid) {
  auto r = voxel("ingest " + inputs(8) + " --out " + q(path("ds")));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("capped"), std::string::npos) << r.err;
  const DatasetReader ds(path("ds"));
  EXPECT_EQ(ds.m.width, 4 * 32);
  EXPECT_EQ(ds.m.extra["grid"]["capped"], true);
}

TEST_F(ResolutionCli, DemAndMetresChooseTheGrid) {
  const std::string in = inputs(2);
  ASSERT_EQ(voxel("ingest " + in + " --out " + q(path("dem")) + " --resolution dem").status, 0);
  EXPECT_EQ(DatasetReader(path("dem")).m.width, 32);
  ASSERT_EQ(voxel("ingest " + in + " --out " + q(path("m")) + " --resolution 10").status, 0);
  EXPECT_EQ(DatasetReader(path("m")).m.width, 4 * 32);
  auto r = voxel("ingest " + in + " --out " + q(path("img")) + " --resolution imagery");
  EXPECT_EQ(r.err.find("capped"), std::string::npos) << r.err;
  EXPECT_EQ(DatasetReader(path("img")).m.width, 2 * 32);
}

TEST_F(ResolutionCli, BadValuesAreRefusedNamingTheFlag) {
  const std::string in = inputs(2);
  for (const char* bad : {"0", "-3", "nan", "inf", "abc", "10m", "0.00001"}) {
    auto r = voxel("ingest " + in + " --out " + q(path("bad")) + " --resolution " + bad);
    EXPECT_EQ(r.status, 2) << bad << ": " << r.err;
    EXPECT_NE(r.err.find("--resolution"), std::string::npos) << bad << ": " << r.err;
    EXPECT_FALSE(fs::exists(path("bad"))) << bad;
  }
}

}  // namespace
