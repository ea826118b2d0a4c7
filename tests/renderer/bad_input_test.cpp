// Bad inputs to the renderer library: each is a voxel::Error naming the file or parameter.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "temp_dir.hpp"
#include "test_terrain.hpp"
#include "voxel/codec/png.hpp"
#include "voxel/core/error.hpp"
#include "voxel/ingest/dataset_writer.hpp"
#include "voxel/render/dataset.hpp"
#include "voxel/render/map_pair.hpp"
#include "voxel/render/png.hpp"
#include "voxel/render/render.hpp"

using voxel::codec::encode_png;
using voxel::codec::write_png;

using namespace voxel;
using namespace voxel::test;

namespace {

// Runs f and returns the Error's message ("" when nothing was thrown).
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

void write_bytes(const std::string& path, const std::string& bytes) { std::ofstream(path, std::ios::binary) << bytes; }

GreyImage grey(int w, int h, int bits = 8) {
  GreyImage g{.width = w, .height = h, .bits = bits};
  g.value.assign(std::size_t(w) * h, 7);
  return g;
}

}  // namespace

TEST(BadInput, MissingPngNamesTheFile) {
  TempDir dir;
  auto msg = error_of([&] { read_png_rgb(dir / "nope.png"); });
  EXPECT_NE(msg.find("nope.png"), std::string::npos) << msg;
}

TEST(BadInput, NotAPngNamesTheFile) {
  TempDir dir;
  write_bytes(dir / "text.png", "this is not a png at all");
  auto msg = error_of([&] { read_png_grey(dir / "text.png"); });
  EXPECT_NE(msg.find("text.png"), std::string::npos);
  EXPECT_NE(msg.find("not a PNG"), std::string::npos) << msg;
}

TEST(BadInput, TruncatedPngNamesTheFile) {
  TempDir dir;
  Image img(200, 200);
  for (std::size_t i = 0; i < img.rgb.size(); ++i) img.rgb[i] = std::uint8_t(i * 31 % 251);
  auto bytes = encode_png(img, {});
  write_bytes(dir / "cut.png", std::string(bytes.begin(), bytes.begin() + bytes.size() / 2));
  auto msg = error_of([&] { read_png_rgb(dir / "cut.png"); });
  EXPECT_NE(msg.find("cut.png"), std::string::npos) << msg;
  write_png(dir / "cut_grey.png", grey(300, 300));
  std::ifstream in(dir / "cut_grey.png", std::ios::binary);
  std::string all((std::istreambuf_iterator<char>(in)), {});
  write_bytes(dir / "cut_grey.png", all.substr(0, all.size() - 40));
  msg = error_of([&] { read_png_grey(dir / "cut_grey.png"); });
  EXPECT_NE(msg.find("cut_grey.png"), std::string::npos) << msg;
}

TEST(BadInput, ColourPngAsHeightMapIsRefused) {
  TempDir dir;
  write_png(dir / "c.png", Image(8, 8));
  auto msg = error_of([&] { read_png_grey(dir / "c.png"); });
  EXPECT_NE(msg.find("greyscale"), std::string::npos) << msg;
}

TEST(BadInput, MapSizesThatDifferByNoIntegerFactorAreRefused) {
  TempDir dir;
  write_png(dir / "c.png", Image(150, 150));
  write_png(dir / "h.png", grey(100, 100));
  auto msg = error_of([&] { open_map_pair(dir / "c.png", dir / "h.png"); });
  EXPECT_NE(msg.find("h.png"), std::string::npos) << msg;
  EXPECT_NE(msg.find("integer factor"), std::string::npos) << msg;
  write_png(dir / "h2.png", grey(75, 50));  // factor 2 on x, 3 on y
  EXPECT_NE(error_of([&] { open_map_pair(dir / "c.png", dir / "h2.png"); }), "");
}

TEST(BadInput, HalfSizeHeightMapOpensScaledUpWithANotice) {
  TempDir dir;
  write_png(dir / "c.png", Image(64, 64));
  write_png(dir / "h.png", grey(32, 32));
  std::string notice;
  auto t = open_map_pair(dir / "c.png", dir / "h.png", [&](const std::string& m) { notice = m; });
  EXPECT_EQ(t->info().width, 64);
  EXPECT_NE(notice.find("scaled up x2"), std::string::npos) << notice;
  EXPECT_NEAR(terrain_height_cells(*t, 10, 10), 7, 1e-9);
}

TEST(BadInput, MapArgumentWithoutColon) {
  auto msg = error_of([] { split_map_argument("only.png"); });
  EXPECT_NE(msg.find("--map"), std::string::npos) << msg;
}

TEST(BadInput, UnknownQualityNamesIt) {
  auto msg = error_of([] { quality_preset("ultra"); });
  EXPECT_NE(msg.find("quality"), std::string::npos) << msg;
}

namespace {

// A small valid dataset of 3x2 tiles of 4 samples, 2 levels, written with DatasetWriter.
std::string write_small_dataset(const TempDir& dir, const std::string& name = "ds") {
  Manifest m{.width = 10,
             .height = 6,
             .tile_size = 4,
             .levels = 2,
             .bits = 16,
             .scale = 0.5,
             .offset = -10,
             .min_m = -10,
             .max_m = 100};
  DatasetWriter w(dir / name, m, false);
  TerrainInfo info = m.info(name);
  for (int k = 0; k < m.levels; ++k)
    for (int ty = 0; ty < info.tiles_y(k); ++ty)
      for (int tx = 0; tx < info.tiles_x(k); ++tx) {
        int tw = std::min(4, info.level_width(k) - tx * 4), th = std::min(4, info.level_height(k) - ty * 4);
        w.write_tile(k, tx, ty, grey(tw, th, 16), Image(tw, th));
      }
  w.commit(m);
  return dir / name;
}

void edit_manifest(const std::string& ds, const std::function<void(nlohmann::json&)>& edit) {
  std::ifstream in(ds + "/manifest.json");
  nlohmann::json j = nlohmann::json::parse(in);
  edit(j);
  std::ofstream(ds + "/manifest.json") << j.dump();
}

}  // namespace

TEST(BadInput, ManifestErrorsNameTheManifestAndKey) {
  TempDir dir;
  auto ds = write_small_dataset(dir);
  EXPECT_NO_THROW(open_dataset(ds, nullptr));
  edit_manifest(ds, [](nlohmann::json& j) { j.erase("tile_size"); });
  auto msg = error_of([&] { open_dataset(ds, nullptr); });
  EXPECT_NE(msg.find("manifest.json"), std::string::npos) << msg;
  EXPECT_NE(msg.find("tile_size"), std::string::npos) << msg;
  edit_manifest(ds, [](nlohmann::json& j) {
    j["tile_size"] = 4;
    j["levels"] = 99;
  });
  EXPECT_NE(error_of([&] { open_dataset(ds, nullptr); }).find("levels"), std::string::npos);
  edit_manifest(ds, [](nlohmann::json& j) {
    j["levels"] = 2;
    j["width"] = -3;
  });
  EXPECT_NE(error_of([&] { open_dataset(ds, nullptr); }).find("width"), std::string::npos);
  std::ofstream(ds + "/manifest.json") << "{ not json";
  EXPECT_NE(error_of([&] { open_dataset(ds, nullptr); }).find("not valid JSON"), std::string::npos);
  EXPECT_NE(error_of([&] { open_dataset(dir / "missing", nullptr); }).find("missing"), std::string::npos);
}

TEST(BadInput, AManifestThatLiesAboutItsTilesIsCaughtNamingTheTile) {
  TempDir dir;
  auto ds = write_small_dataset(dir);
  // Claims 20 samples wide: tile 2_0 must then be 4 wide, but it is 2.
  edit_manifest(ds, [](nlohmann::json& j) { j["width"] = 12; });
  auto t = open_dataset(ds, nullptr);
  auto msg = error_of([&] { t->tile(0, 2, 0); });
  EXPECT_NE(msg.find("2_0.png"), std::string::npos) << msg;
  // A 16-bit manifest over an 8-bit tile.
  TempDir dir2;
  auto ds2 = write_small_dataset(dir2);
  write_png(tile_path(ds2, 0, 1, 1, false), grey(4, 2, 8));
  msg = error_of([&] { open_dataset(ds2, nullptr)->tile(0, 1, 1); });
  EXPECT_NE(msg.find("8-bit"), std::string::npos) << msg;
  // A missing tile file, found when a render needs it.
  std::filesystem::remove(tile_path(ds2, 0, 0, 0, true));
  Camera c{.x = 1, .y = 5, .z = 100, .width = 8, .height = 8};
  msg = error_of([&] { render(*open_dataset(ds2, nullptr), c, {}, quality_preset("fast")); });
  EXPECT_NE(msg.find("0_0.png"), std::string::npos) << msg;
}

TEST(BadInput, WriterRefusesToReplaceWithoutOverwriteAndLeavesNothingHalfDone) {
  TempDir dir;
  auto ds = write_small_dataset(dir);
  Manifest m = read_manifest(ds);
  EXPECT_NE(error_of([&] { DatasetWriter w(ds, m, false); }).find("already exists"), std::string::npos);
  {
    DatasetWriter w(dir / "half", m, false);
    w.write_tile(0, 0, 0, grey(4, 4, 16), Image(4, 4));
    // destroyed without commit()
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "half"));
  int leftovers = 0;
  for (auto& e : std::filesystem::directory_iterator(dir.path())) leftovers += e.path().filename() != "ds";
  EXPECT_EQ(leftovers, 0);
}

TEST(BadInput, SceneValuesAreChecked) {
  auto terrain = flat_terrain(16, 16, 0, true);
  Scene s{.fog_distance = -1};
  auto msg = error_of([&] { render(*terrain, Camera{}, s, quality_preset("fast")); });
  EXPECT_NE(msg.find("fog"), std::string::npos) << msg;
  s.fog_distance.reset();
  s.vertical_exaggeration = NAN;
  EXPECT_NE(error_of([&] { render(*terrain, Camera{}, s, quality_preset("fast")); }).find("exaggeration"),
            std::string::npos);
}

// The renderer names its own fields, and lists every name it can throw: the server and the CLI
// map each to a parameter (tests/server/field_names_test.cpp checks their table against the list).
TEST(BadInput, ErrorsNameTheRenderersFieldsAndEveryNameIsListed) {
  auto terrain = flat_terrain(16, 16, 0, true);
  const auto& listed = render_error_fields();
  auto subject_of = [&](const Camera& c, const Scene& s, const Quality& q) {
    try {
      render(*terrain, c, s, q);
    } catch (const Error& e) {
      return e.subject();
    }
    return std::string("(no error)");
  };
  const Quality fast = quality_preset("fast");
  struct CameraCase {
    void (*bad)(Camera&);
    const char* field;
  } camera_cases[] = {
      {[](Camera& c) { c.x = NAN; }, "camera.x"},
      {[](Camera& c) { c.y = INFINITY; }, "camera.y"},
      {[](Camera& c) { c.z = NAN; }, "camera.z"},
      {[](Camera& c) { c.heading_deg = NAN; }, "camera.heading_deg"},
      {[](Camera& c) { c.pitch_deg = 90; }, "camera.pitch_deg"},
      {[](Camera& c) { c.fov_deg = 0.05; }, "camera.fov_deg"},
      {[](Camera& c) { c.distance = -1; }, "camera.distance"},
      {[](Camera& c) { c.near = 0; }, "camera.near"},
      {[](Camera& c) { c.width = 0; }, "camera.width"},
      {[](Camera& c) { c.height = 0; }, "camera.height"},
  };
  for (const auto& k : camera_cases) {
    Camera c;
    k.bad(c);
    EXPECT_EQ(subject_of(c, Scene{}, fast), k.field);
    EXPECT_NE(std::find(listed.begin(), listed.end(), k.field), listed.end()) << k.field;
  }
  struct SceneCase {
    void (*bad)(Scene&);
    const char* field;
  } scene_cases[] = {
      {[](Scene& s) { s.fog_distance = 0; }, "scene.fog_distance"},
      {[](Scene& s) { s.sea_level = NAN; }, "scene.sea_level"},
      {[](Scene& s) { s.refraction = 1; }, "scene.refraction"},
      {[](Scene& s) { s.earth_radius_m = 0; }, "scene.earth_radius_m"},
      {[](Scene& s) { s.vertical_exaggeration = 0; }, "scene.vertical_exaggeration"},
      // The caps of the parameter table (params.cpp), which the renderer checks itself.
      {[](Scene& s) { s.vertical_exaggeration = 1000.5; }, "scene.vertical_exaggeration"},
      {[](Scene& s) { s.sea_level = 1e7 + 1; }, "scene.sea_level"},
  };
  for (const auto& k : scene_cases) {
    Scene s;
    k.bad(s);
    EXPECT_EQ(subject_of(Camera{}, s, fast), k.field);
    EXPECT_NE(std::find(listed.begin(), listed.end(), k.field), listed.end()) << k.field;
  }
  Quality q = fast;
  q.supersample = 0;
  EXPECT_EQ(subject_of(Camera{}, Scene{}, q), "quality.supersample");
  q = fast;
  q.step_min = q.step_growth = 0;
  EXPECT_EQ(subject_of(Camera{}, Scene{}, q), "quality.step_min");
  q = fast;
  q.step_increment = -1;
  EXPECT_EQ(subject_of(Camera{}, Scene{}, q), "quality.step_increment");
  for (const double shift : {-0.1, 1.0, double(NAN)}) {
    q = fast;
    q.span_shift = shift;
    EXPECT_EQ(subject_of(Camera{}, Scene{}, q), "quality.span_shift") << shift;
  }
  try {
    quality_preset("ultra");
    ADD_FAILURE() << "ultra is no preset";
  } catch (const Error& e) {
    EXPECT_EQ(e.subject(), "quality");
  }
  for (const char* f :
       {"quality.supersample", "quality.step_min", "quality.step_increment", "quality.span_shift", "quality"})
    EXPECT_NE(std::find(listed.begin(), listed.end(), f), listed.end()) << f;
}

TEST(BadInput, PartialFoldersOfDeadWritersAreRemovedByTheNextWriter) {
  TempDir dir;
  // A writer killed mid-way leaves ".ds.partial-<pid>-<random>"; pid 2^22 + 12345 is not running.
  std::filesystem::create_directories(dir / ".ds.partial-4206649-deadbeef/L0");
  auto ds = write_small_dataset(dir);
  EXPECT_FALSE(std::filesystem::exists(dir / ".ds.partial-4206649-deadbeef"));
  EXPECT_TRUE(std::filesystem::exists(ds + "/manifest.json"));
}
