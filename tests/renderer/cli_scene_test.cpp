// `voxel render --sea-level --water --curvature --refraction` as a user runs them (issue 10): water
// exactly where the terrain is below the sea level, curvature on by default for a georeferenced
// dataset and visible at long distance, and every bad value an error naming its flag.
#include <gtest/gtest.h>

#include <cstdlib>

#include "flood_check.hpp"
#include "generated_dataset.hpp"
#include "run_command.hpp"
#include "temp_dir.hpp"
#include "voxel/render/png.hpp"

using namespace voxel;

namespace {

std::pair<int, std::string> voxel_render(const std::string& args) {
  return test::run_command(std::string(VOXEL_BINARY) + " render " + args);
}

class Cli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir();
    test::write_generated_dataset(*dir_ / "hills");
    // The same hills with 1 km cells and a CRS (UTM 33N): 190 km of them curve 2.1 km down.
    test::GeneratedDataset wide;
    wide.cell_size_m = 1000;
    wide.extra = {{"crs", {{"wkt", "EPSG:32633"}, {"epsg", 32633}}},
                  {"geotransform", {350000, 1000, 0, 6800000, 0, -1000}}};
    test::write_generated_dataset(*dir_ / "wide", wide);
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  // Renders the dataset with `args` to out.png and reads it back.
  static Image render(const std::string& dataset, const std::string& args) {
    const std::string out = *dir_ / "out.png";
    auto [status, output] = voxel_render("--dataset " + *dir_ / dataset + " " + args + " --out " + out);
    EXPECT_EQ(status, 0) << args << ": " << output;
    return status == 0 ? read_png_rgb(out) : Image();
  }
  static test::TempDir* dir_;
};

test::TempDir* Cli::dir_ = nullptr;

const std::string kHillsView = "--x 150 --y 190 --alt 150 --heading 0 --pitch -20 --width 96 --height 64";

}  // namespace

TEST_F(Cli, SeaLevelFloodsExactlyTheTerrainBelowIt) {
  const std::string view = kHillsView + " --quality reference";
  const Image dry = render("hills", view);
  const Image wet = render("hills", view + " --sea-level 60 --water FF00FF");
  const auto n = test::check_flooding(dry, wet, 60, true);
  EXPECT_GT(n.below, 200);
  EXPECT_GT(n.above, 200);
  // The underscore spelling is the same flag; a sea below every hill changes no terrain pixel
  // (beyond the map's edge the sea goes on: sky pixels there may turn to water, docs/camera.md).
  EXPECT_EQ(render("hills", view + " --sea_level 60 --water ff00ff").rgb, wet.rgb);
  const auto low = test::check_flooding(dry, render("hills", view + " --sea-level -5 --water FF00FF"), -5, true);
  EXPECT_EQ(low.below, 0);
  EXPECT_GT(low.above, 200);
}

TEST_F(Cli, CurvatureIsOnByDefaultForAGeoreferencedDataset) {
  // A 2 degree fov (F = 4583 pixels): the sea horizon's dip from 130 m, 0.37 degree, is ~ 30 rows.
  const std::string view =
      "--x 150 --y 198 --alt 130 --heading 0 --pitch 0 --fov 2 --width 160 --height 120 --distance 195"
      " --quality fast --sky 0000FF";
  const Image by_default = render("wide", view), on = render("wide", view + " --curvature on"),
              off = render("wide", view + " --curvature off");
  EXPECT_EQ(by_default.rgb, on.rgb);
  EXPECT_NE(on.rgb, off.rgb);
  auto sky_below_horizon = [](const Image& img) {
    int n = 0;
    for (int y = img.height / 2; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) n += img.pixel(x, y)[0] == 0 && img.pixel(x, y)[1] == 0;
    return n;
  };
  EXPECT_GT(sky_below_horizon(on), sky_below_horizon(off) + 100);
  const Image refracted = render("wide", view + " --refraction 0.7");
  EXPECT_LT(sky_below_horizon(refracted), sky_below_horizon(on));
  EXPECT_GT(sky_below_horizon(refracted), sky_below_horizon(off));
  // Without a CRS the default is off.
  const std::string level = "--x 150 --y 190 --alt 125 --pitch 0 --width 96 --height 64 --quality fast --distance 300";
  EXPECT_EQ(render("hills", level).rgb, render("hills", level + " --curvature off").rgb);
}

TEST_F(Cli, BadValuesExitNonZeroNamingTheFlag) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--sea-level abc", "--sea-level"}, {"--sea-level nan", "--sea-level"},    {"--sea-level inf", "--sea-level"},
      {"--water 12345", "--water"},       {"--water GG0000", "--water"},         {"--curvature yes", "--curvature"},
      {"--refraction 1", "--refraction"}, {"--refraction -1.5", "--refraction"}, {"--refraction x", "--refraction"},
  };
  for (const auto& [args, flag] : cases) {
    auto [status, output] =
        voxel_render("--dataset " + *dir_ / "hills" + " " + kHillsView + " " + args + " --out " + *dir_ / "bad.png");
    EXPECT_NE(status, 0) << args << ": " << output;
    EXPECT_NE(output.find(flag), std::string::npos) << args << " does not name " << flag << ": " << output;
  }
}
