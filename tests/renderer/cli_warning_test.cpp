// Issue 26: `voxel render` of a view that shows nothing still writes it and exits 0, and says so
// in one line on stderr; a normal view prints no warning. The real command, its stderr alone.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "map_pair_files.hpp"
#include "temp_dir.hpp"
#include "voxel/codec/png.hpp"
#include "voxel/render/png.hpp"

using namespace voxel;
using namespace voxel::test;

namespace {

struct CliRun {
  int exit_code;
  std::string err;  // stderr alone
};

CliRun render_cli(const TempDir& dir, const std::string& args) {
  const std::string cmd =
      std::string(VOXEL_BINARY) + " render " + args + " >" + dir / "stdout.txt" + " 2>" + dir / "stderr.txt";
  const int status = std::system(cmd.c_str());
  std::ifstream in(dir / "stderr.txt");
  std::stringstream err;
  err << in.rdbuf();
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, err.str()};
}

// A 64 x 64 map pair (periodic): flat ground at code 100, coloured so that it is not the sky.
std::string make_pair(const TempDir& dir) {
  return write_map_pair_files(dir, [](int, int) { return 100; });
}

std::string view(const TempDir& dir, const std::string& camera) {
  return "--map " + make_pair(dir) + " " + camera +
         " --heading 30 --fov 90 --width 64 --height 48 --distance 300 --out " + dir / "o.png";
}

}  // namespace

TEST(CliWarning, ACameraUnderTheGroundRendersAndWarnsOnStderr) {
  TempDir dir;
  // 2 m above the ground under it, then 2 m below it (alt_ref agl: metres above the ground).
  for (const std::string quality : {"fast", "reference"}) {
    const CliRun under =
        render_cli(dir, view(dir, "--x 40 --y 40 --alt -2 --alt-ref agl --pitch -10 --quality " + quality));
    ASSERT_EQ(under.exit_code, 0) << under.err;
    EXPECT_EQ(under.err, "voxel render: warning: camera below the terrain\n") << quality;
    EXPECT_EQ(read_png_header(dir / "o.png").width, 64);
    const CliRun over =
        render_cli(dir, view(dir, "--x 40 --y 40 --alt 2 --alt-ref agl --pitch -10 --quality " + quality));
    ASSERT_EQ(over.exit_code, 0) << over.err;
    EXPECT_EQ(over.err, "") << quality;
  }
}

// Looking up at 80 degrees from 250 m over flat ground at 100: nothing but sky.
TEST(CliWarning, AViewOfOnlySkyRendersAndWarnsOnStderr) {
  TempDir dir;
  const CliRun sky = render_cli(dir, view(dir, "--x 10 --y 50 --alt 250 --pitch 80 --quality balanced"));
  ASSERT_EQ(sky.exit_code, 0) << sky.err;
  EXPECT_EQ(sky.err, "voxel render: warning: no terrain in view\n");
  EXPECT_TRUE(std::ifstream(dir / "o.png").good());
  // -q keeps warnings (errors and warnings only), as `voxel ingest` does.
  EXPECT_EQ(render_cli(dir, view(dir, "--x 10 --y 50 --alt 250 --pitch 80 -q")).err,
            "voxel render: warning: no terrain in view\n");
  const CliRun ground = render_cli(dir, view(dir, "--x 10 --y 50 --alt 250 --pitch -10 --quality balanced"));
  ASSERT_EQ(ground.exit_code, 0) << ground.err;
  EXPECT_EQ(ground.err, "");
}
