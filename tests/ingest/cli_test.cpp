// `voxel ingest` as users run it: exit status, messages naming the file or option, --json,
// no progress bar when stderr is not a terminal, and a SIGKILL mid-ingest leaving no dataset.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <csignal>
#include <fstream>
#include <sstream>
#include <thread>

#include "ingest_test_support.hpp"

namespace {

using namespace ingest_test;

// Concatenates by appending (string literal + std::string trips GCC 12's -Wrestrict, PR 105329).
template <class... Parts>
std::string cat(const Parts&... parts) {
  std::string out;
  (out.append(parts), ...);
  return out;
}
// 'path' quoted for the shell.
std::string q(const std::string& p) { return cat("'", p, "'"); }

struct CliRun {
  int status = -1;
  std::string out, err;
};

class Cli : public Scratch {
 protected:
  CliRun voxel(const std::string& args) {
    CliRun r;
    const std::string cmd = cat(q(VOXEL_BINARY), " ", args, " > ", q(path("stdout")), " 2> ", q(path("stderr")));
    const int rc = std::system(cmd.c_str());
    r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
    r.out = slurp(path("stdout"));
    r.err = slurp(path("stderr"));
    return r;
  }
  static std::string slurp(const std::string& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  std::string dem() {
    const std::string d = path("dem.tif");
    write_dem(d, 64, 48, {500000, 10, 0, 7000000, 0, -10}, "EPSG:32633", [](int i, int j) { return 3 * i - j; });
    return d;
  }
};

TEST_F(Cli, IngestWritesADatasetAndJsonSummary) {
  auto r = voxel(cat("ingest ", q(dem()), " --out ", q(path("ds")), " --json --bits 8 --tile 32"));
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["width"], 64);
  EXPECT_EQ(j["levels"], 2);
  EXPECT_EQ(j["tiles"], 4 + 1);
  EXPECT_LE(j["max_quantisation_error_m"].get<double>(), j["scale"].get<double>() / 2 + 1e-12);
  EXPECT_EQ(r.err.find('\r'), std::string::npos);  // no progress bar: stderr is a file
  EXPECT_EQ(DatasetReader(path("ds")).m.bits, 8);
}

TEST_F(Cli, EveryFlagOfTheInterfaceIsAccepted) {
  const std::string img = path("img.tif");
  write_rgb(img, 64, 48, {500000, 10, 0, 7000000, 0, -10}, "EPSG:32633",
            [](int i, int j) { return unsigned(i * 4) << 16 | unsigned(j * 5); });
  auto r = voxel(cat("ingest ", q(dem()), " --imagery ", q(img), " --out ", q(path("ds")),
                     " --bits 16 --tile 64 --periodic --hillshade zevenbergen-thorne --azimuth 100 --altitude 30"
                     " --z-factor 2 --color imagery --shadows --exaggeration 1.5 --target-crs EPSG:32633"
                     " --resolution 20 --force --json"));
  ASSERT_EQ(r.status, 0) << r.err;
  DatasetReader ds(path("ds"));
  EXPECT_TRUE(ds.m.periodic);
  EXPECT_NEAR(ds.m.cell_size_m[0], 20, 1e-9);
  EXPECT_EQ(ds.m.extra["hillshade"]["algorithm"], "zevenbergen-thorne");
  EXPECT_EQ(ds.m.extra["vertical_exaggeration"], 1.5);
}

TEST_F(Cli, TheFlagsOfIssue10AreAcceptedAndRecorded) {
  const std::string img = path("img.tif");
  write_rgb(img, 64, 48, {500000, 10, 0, 7000000, 0, -10}, "EPSG:32633",
            [](int i, int j) { return unsigned(i * 4) << 16 | unsigned(j * 5); });
  const std::string holes = path("holes.tif");
  write_dem(
      holes, 64, 48, {500000, 10, 0, 7000000, 0, -10}, "EPSG:32633",
      [](int i, int j) { return i > 40 ? -9999.0 : 3.0 * i - j; }, -9999.0);
  auto r = voxel(cat("ingest ", q(holes), " --out ", q(path("ds")),
                     " --fill-distance 4 --nodata-as sea --color relief --relief-colors bathymetric"
                     " --hillshade none --ao --ao-directions 8 --ao-radius 10 --resampling cubic --json"));
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["nodata_samples"].get<int>(), 0);
  DatasetReader ds(path("ds"));
  EXPECT_EQ(ds.m.nodata_as, "sea");
  EXPECT_EQ(ds.m.extra["hillshade"]["algorithm"], "none");
  EXPECT_EQ(ds.m.extra["ambient_occlusion"]["directions"], 8);
  EXPECT_EQ(ds.m.extra["fill_distance"], 4);
  auto info = voxel(cat("info ", q(path("ds"))));
  ASSERT_EQ(info.status, 0) << info.err;
  EXPECT_NE(info.out.find("nodata      " + std::to_string(ds.m.nodata_samples) + " samples (code 0, as sea)"),
            std::string::npos)
      << info.out;
  auto bands = voxel(cat("ingest ", q(dem()), " --imagery ", q(img), " --bands 3,2,1 --out ", q(path("ds2"))));
  ASSERT_EQ(bands.status, 0) << bands.err;
  EXPECT_EQ(DatasetReader(path("ds2")).m.extra["imagery"]["bands"], nlohmann::json({3, 2, 1}));
}

TEST_F(Cli, BadInputsExitNonZeroNamingTheFileOrOption) {
  const std::string good = dem();
  std::ofstream(path("text.tif")) << "hello";
  write_dem(path("dot.tif"), 1, 1, {0, 10, 0, 0, 0, -10}, "EPSG:32633", [](int, int) { return 1; });
  write_dem(
      path("void.tif"), 8, 8, {0, 10, 0, 0, 0, -10}, "EPSG:32633", [](int, int) { return -1; }, -1.0);
  write_dem(path("plain.tif"), 8, 8, {}, "", [](int, int) { return 1; });
  write_rgb(path("far.tif"), 8, 8, {900000, 10, 0, 7000000, 0, -10}, "EPSG:32633", [](int, int) { return 0u; });
  struct Case {
    std::string args, must_name;
  };
  const Case cases[] = {
      {q(path("text.tif")), path("text.tif")},
      {q(path("dot.tif")), path("dot.tif")},
      {q(path("void.tif")), path("void.tif")},
      {q(path("plain.tif")), "--cell-size"},
      {cat(q(good), " --imagery ", q(path("far.tif"))), path("far.tif")},
      {cat(q(good), " --altitude 95"), "--altitude"},
      {cat(q(good), " --bits 12"), "--bits"},
      {cat(q(good), " --hillshade phong"), "--hillshade"},
      {cat(q(good), " --target-crs NOT_A_CRS"), "--target-crs"},
      {cat(q(good), " --fill-distance -1"), "--fill-distance"},
      {cat(q(good), " --nodata-as lake"), "--nodata-as"},
      {cat(q(good), " --color relief --relief-colors rainbow"), "--relief-colors"},
      {cat(q(good), " --color relief"), "--color"},
      {cat(q(good), " --ao --ao-radius 0"), "--ao-radius"},
      {cat(q(good), " --bands 3,2"), "--bands"},
      {cat(q(good), " --stretch p98-2"), "--stretch"},
      {cat(q(good), " --stretch pfoo"), "--stretch"},
      {cat(q(good), " --resampling sinc"), "--resampling"},
  };
  for (const auto& c : cases) {
    auto r = voxel(cat("ingest ", c.args, " --out ", q(path("ds"))));
    EXPECT_NE(r.status, 0) << c.args;
    EXPECT_NE(r.err.find(c.must_name), std::string::npos) << c.args << "\nstderr: " << r.err;
    EXPECT_FALSE(fs::exists(path("ds"))) << c.args;
  }
  // Existing dataset: refused without --force, replaced with it.
  ASSERT_EQ(voxel(cat("ingest ", q(good), " --out ", q(path("ds")))).status, 0);
  auto again = voxel(cat("ingest ", q(good), " --out ", q(path("ds"))));
  EXPECT_NE(again.status, 0);
  EXPECT_NE(again.err.find("--force"), std::string::npos);
  EXPECT_EQ(voxel(cat("ingest ", q(good), " --out ", q(path("ds")), " --force")).status, 0);
}

TEST_F(Cli, SigkillMidIngestLeavesNoDatasetAndTheNextRunSucceeds) {
  // A DEM big enough that ingest runs for a while (about a second on a 2-core VM).
  const std::string big = path("big.tif");
  write_dem(big, 2000, 1500, {500000, 10, 0, 7000000, 0, -10}, "EPSG:32633",
            [](int i, int j) { return 500 + 200 * std::sin(i * 0.01) * std::cos(j * 0.013); });
  const std::string out = path("ds");
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    if (!freopen("/dev/null", "w", stderr)) _exit(126);
    execl(VOXEL_BINARY, VOXEL_BINARY, "ingest", big.c_str(), "--out", out.c_str(), "--shadows", (char*)nullptr);
    _exit(127);
  }
  // Kill once the temporary folder exists (the writer has started), or after 3 s at most.
  bool started = false;
  for (int k = 0; k < 300 && !started; ++k) {
    for (const auto& e : fs::directory_iterator(dir_))
      if (e.is_directory() && e.path().filename().string() != "ds") started = true;
    if (!started) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "ingest finished before it could be killed; make the DEM bigger";
  EXPECT_FALSE(fs::exists(out + "/manifest.json"));
  EXPECT_FALSE(fs::exists(out));
  auto r = voxel(cat("ingest ", q(big), " --out ", q(out)));
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(out + "/manifest.json"));
}

TEST_F(Cli, FullDiskIsAClearErrorAndLeavesNoDataset) {
  // RLIMIT_FSIZE makes every write past 256 KiB fail with EFBIG, as a full disk would (the
  // work raster alone is 5 MB), without needing a small file system.
  const std::string src = shared_geotiff("longyearbyen_DEM_1995.tif");
  SKIP_WITHOUT_SHARED(src);
  const std::string out = path("ds"), err = path("stderr");
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    signal(SIGXFSZ, SIG_IGN);
    rlimit limit{256 * 1024, 256 * 1024};
    setrlimit(RLIMIT_FSIZE, &limit);
    if (!freopen(err.c_str(), "w", stderr)) _exit(126);
    execl(VOXEL_BINARY, VOXEL_BINARY, "ingest", src.c_str(), "--out", out.c_str(), (char*)nullptr);
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  const std::string message = slurp(err);
  EXPECT_NE(message.find("error"), std::string::npos) << message;
  EXPECT_NE(message.find(path("")), std::string::npos) << "names a path in the target folder: " << message;
  EXPECT_FALSE(fs::exists(out));
  for (const auto& e : fs::directory_iterator(dir_))  // no temporary folder left either
    EXPECT_EQ(e.path().filename().string().find("partial"), std::string::npos) << e.path();
}

}  // namespace
