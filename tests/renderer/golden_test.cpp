// Golden images: each preset on a generated terrain, against PNGs in tests/golden/, two ways.
// - Bytes: the FNV-1a hash of the rendered RGB bytes must equal tests/golden/hashes.txt, so any
//   change of any pixel is seen.
// - Tolerance: mean absolute error and worst channel against the golden PNG, per preset, bounded
//   at about 1.3x what was measured (figures beside kTolerance), so that the size of a change is
//   reported and a large one fails even where the hash was regenerated.
// Regenerate on purpose only, with the one command (it refuses to run when CI=true):
//   bash scripts/regenerate_goldens.sh build
// A leaked VOXEL_REGENERATE_GOLDEN rewrites the files and then FAILS the run, never skips it.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "image_metrics.hpp"
#include "test_terrain.hpp"
#include "voxel/codec/png.hpp"
#include "voxel/core/hash.hpp"
#include "voxel/render/png.hpp"
#include "voxel/render/render.hpp"

using voxel::codec::write_png;

using namespace voxel;
using namespace voxel::test;

namespace {

const std::string kGoldenDir = std::string(VOXEL_SOURCE_DIR) + "/tests/golden/";
const std::string kHashFile = kGoldenDir + "hashes.txt";

// Against the committed PNG, per preset: MAE (0..255) at most and worst channel difference at
// most, about 1.3x the drift measured before the goldens were last regenerated (balanced MAE
// 0.0165, worst 37; high 0.0140, worst 16; fast and reference 0 and 0, so exact), measured with
//   build/tests/renderer/golden_test   (it prints MAE, worst and hash per preset)
struct Tolerance {
  double max_mae;
  int max_worst;
};
const std::map<std::string, Tolerance> kTolerance = {
    {"fast", {0.0, 0}},
    {"balanced", {0.022, 48}},
    {"high", {0.018, 21}},
    {"reference", {0.0, 0}},
};

Image render_golden_view(const std::string& quality) {
  auto terrain = hills_terrain(256);
  Camera c{.x = 30.5,
           .y = 200.25,
           .z = 85,
           .heading_deg = 25,
           .pitch_deg = -12,
           .width = 160,
           .height = 100,
           .distance = 700};
  Scene scene{.fog_distance = 900};
  return render(*terrain, c, scene, quality_preset(quality)).image;
}

// The hash covers the size and the bytes, so a resized image cannot collide with the old one.
std::string image_hash(const Image& img) {
  const std::uint32_t size[2] = {std::uint32_t(img.width), std::uint32_t(img.height)};
  return hex16(fnv1a(img.rgb.data(), img.rgb.size(), fnv1a(size, sizeof size)));
}

// hashes.txt: one "quality hash" a line.
std::map<std::string, std::string> read_hashes() {
  std::map<std::string, std::string> out;
  std::ifstream in(kHashFile);
  std::string quality, hash;
  while (in >> quality >> hash) out[quality] = hash;
  return out;
}

void write_hash(const std::string& quality, const std::string& hash) {
  auto hashes = read_hashes();
  hashes[quality] = hash;
  std::ofstream out(kHashFile);
  for (const auto& [q, h] : hashes) out << q << " " << h << "\n";
}

}  // namespace

class Golden : public ::testing::TestWithParam<std::string> {};

TEST_P(Golden, PresetMatchesItsGoldenImage) {
  const std::string quality = GetParam();
  const Image img = render_golden_view(quality);
  const std::string path = kGoldenDir + "hills_" + quality + ".png";
  const std::string hash = image_hash(img);
  if (const char* regen = std::getenv("VOXEL_REGENERATE_GOLDEN")) {
    const char* ci = std::getenv("CI");
    ASSERT_FALSE(ci && std::string(ci) == "true") << "VOXEL_REGENERATE_GOLDEN is set under CI=true: refused";
    write_png(path, img);
    write_hash(quality, hash);
    FAIL() << "regenerated " << path << " (hash " << hash << ") because VOXEL_REGENERATE_GOLDEN=" << regen
           << " is set: this run fails so that a leaked variable is never a pass; rerun without it";
  }
  ASSERT_TRUE(std::filesystem::exists(path)) << path << " is missing: regenerate on purpose (see the header)";
  Image golden = read_png_rgb(path);
  ASSERT_EQ(golden.width, img.width);
  ASSERT_EQ(golden.height, img.height);
  const double mae = mean_abs_error(img, golden);
  int worst = 0;
  for (std::size_t i = 0; i < img.rgb.size(); ++i) worst = std::max(worst, std::abs(img.rgb[i] - golden.rgb[i]));
  std::printf("golden %s: MAE %.4f, worst channel %d, hash %s\n", quality.c_str(), mae, worst, hash.c_str());
  const Tolerance& t = kTolerance.at(quality);
  EXPECT_LE(mae, t.max_mae) << quality;
  EXPECT_LE(worst, t.max_worst) << quality;
  const auto hashes = read_hashes();
  ASSERT_TRUE(hashes.count(quality)) << kHashFile << " has no hash for " << quality;
  EXPECT_EQ(hash, hashes.at(quality)) << quality << ": the rendered bytes changed; if on purpose, regenerate "
                                      << "(bash scripts/regenerate_goldens.sh build) and say so in the commit";
}

INSTANTIATE_TEST_SUITE_P(Presets, Golden, ::testing::Values("fast", "balanced", "high", "reference"));
