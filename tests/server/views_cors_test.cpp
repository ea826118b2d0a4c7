// Issue 13 on a real server: CORS preflights, the point and preview routes, look-at and
// exaggeration over HTTP, flyover videos (checked with ffprobe) and the /docs page.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "http_fixture.hpp"
#include "support/run_command.hpp"
#include "voxel/core/error.hpp"
#include "voxel/render/dataset.hpp"
#include "voxel/render/png.hpp"
#include "voxel/render/render.hpp"

using voxel::test::expect_json_error;
using voxel::test::hills_query;
using voxel::test::parse_json;

namespace {

class Views : public voxel::test::HttpSuite {};

std::pair<int, std::string> sh(const std::string& command) { return voxel::test::run_command(command); }

}  // namespace

TEST_F(Views, EveryRouteAnswersAPreflightWithItsMethods) {
  auto c = client();
  httplib::Headers h = {{"Origin", "https://maps.example.org"},
                        {"Access-Control-Request-Method", "POST"},
                        {"Access-Control-Request-Headers", "content-type"}};
  for (const auto& route : server_->server().routes()) {
    std::string path = route.path;
    const auto brace = path.find("{name}");
    if (brace != std::string::npos) path.replace(brace, 6, "hills");
    auto res = c.Options(path.c_str(), h);
    ASSERT_TRUE(res) << path;
    EXPECT_EQ(res->status, 204) << path << ": " << res->body;
    const std::string methods = res->get_header_value("Access-Control-Allow-Methods");
    EXPECT_NE(methods.find(route.method), std::string::npos) << path << ": " << methods;
    EXPECT_NE(methods.find("OPTIONS"), std::string::npos) << path;
    EXPECT_NE(res->get_header_value("Access-Control-Allow-Headers").find("Content-Type"), std::string::npos) << path;
    EXPECT_EQ(res->get_header_value("Access-Control-Allow-Origin"), "*") << path;
  }
  // The flyover POST a page on another origin makes after its preflight.
  auto post = c.Options("/v1/flyover?dataset=hills", h);
  ASSERT_TRUE(post);
  EXPECT_NE(post->get_header_value("Access-Control-Allow-Methods").find("POST"), std::string::npos);
  expect_json_error(c.Options("/no/such/route", h), 404, "", "preflight of an unknown route");
}

TEST(Cors, OnlyConfiguredOriginsAreAllowed) {
  voxel::test::TempDir dir;
  auto config = voxel::test::test_config(voxel::test::write_hills_datasets(dir));
  config.cors.allowed_origins = {"https://good.example"};
  voxel::test::LiveServer server(config);
  auto c = server.client();
  auto good = c.Get("/v1/datasets", {{"Origin", "https://good.example"}});
  ASSERT_TRUE(good);
  EXPECT_EQ(good->get_header_value("Access-Control-Allow-Origin"), "https://good.example");
  EXPECT_NE(good->get_header_value("Vary").find("Origin"), std::string::npos);
  auto bad = c.Get("/v1/datasets", {{"Origin", "https://evil.example"}});
  ASSERT_TRUE(bad);
  EXPECT_FALSE(bad->has_header("Access-Control-Allow-Origin"));
  auto pre = c.Options("/v1/flyover", {{"Origin", "https://evil.example"}, {"Access-Control-Request-Method", "POST"}});
  ASSERT_TRUE(pre);
  EXPECT_FALSE(pre->has_header("Access-Control-Allow-Origin"));
  // A bad origin in the config names the key.
  nlohmann::json j = {{"cors", {{"allowed_origins", {"good.example/path"}}}}};
  try {
    voxel::config_from_json(j, "test");
    FAIL() << "accepted";
  } catch (const voxel::Error& e) {
    EXPECT_EQ(e.subject(), "cors.allowed_origins");
  }
}

TEST_F(Views, PointGivesTheBilinearGroundHeightOr404OffTheMap) {
  auto c = client();
  voxel::Manifest m = voxel::read_manifest(*dir_ / "datasets/hills");
  auto terrain = voxel::open_dataset(*dir_ / "datasets/hills", std::make_shared<voxel::TileCache>(64 << 20));
  for (auto [x, y] : {std::pair{10.0, 20.0}, {150.25, 99.75}, {299.5, 0.5}}) {
    auto res = c.Get(("/v1/datasets/hills/point?x=" + std::to_string(x) + "&y=" + std::to_string(y)).c_str());
    ASSERT_TRUE(res);
    ASSERT_EQ(res->status, 200) << res->body;
    auto j = parse_json(res->body);
    const double cells = voxel::terrain_height_cells(*terrain, x, y);
    const double expected = (cells - voxel::metres_to_cells(terrain->info(), 0)) /
                            (voxel::metres_to_cells(terrain->info(), 1) - voxel::metres_to_cells(terrain->info(), 0));
    EXPECT_NEAR(j["height_m"].get<double>(), expected, 1e-9) << res->body;
    EXPECT_GE(j["height_m"].get<double>(), m.min_m - 1e-9);
    EXPECT_LE(j["height_m"].get<double>(), m.max_m + 1e-9);
    EXPECT_FALSE(j["nodata"].get<bool>());
  }
  // Outside the data (issue 29): 404 naming the parameter, with the dataset's bounds in the message.
  auto off = c.Get("/v1/datasets/hills/point?x=-5&y=10");
  ASSERT_TRUE(off);
  expect_json_error(off, 404, "x", "off the map");
  EXPECT_NE(off->body.find("cells x [0, 300], y [0, 200]"), std::string::npos) << off->body;
  expect_json_error(c.Get("/v1/datasets/hills/point?x=39520&y=-55448"), 404, "x", "far off the map");
  auto edge = c.Get("/v1/datasets/hills/point?x=300&y=200");  // the map's far corner is still on it
  ASSERT_TRUE(edge);
  EXPECT_EQ(edge->status, 200) << edge->body;
  expect_json_error(c.Get("/v1/datasets/hills/point"), 400, "x", "no position");
  expect_json_error(c.Get("/v1/datasets/hills/point?lat=10&lon=20"), 400, "lat", "not georeferenced");
  expect_json_error(c.Get("/v1/datasets/hills/point?x=1&y=2&z=3"), 400, "z", "unknown parameter");
  expect_json_error(c.Get("/v1/datasets/nope/point?x=1&y=2"), 404, "name", "unknown dataset");
}

TEST_F(Views, PreviewIsATopDownMapOfTheRequestedSize) {
  auto c = client();
  auto res = c.Get("/v1/datasets/hills/preview.png?size=150");
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200) << res->body;
  EXPECT_EQ(res->get_header_value("Content-Type"), "image/png");
  auto img = voxel::test::decode_png_rgb(res->body);
  EXPECT_EQ(img.width, 150);  // hills is 300 x 200: the longer side is the size
  EXPECT_EQ(img.height, 100);
  EXPECT_NEAR(std::stod(res->get_header_value("X-Voxel-Cells-Per-Pixel")), 2.0, 1e-9);
  // Top-down: pixel (c, r) averages the level-0 colours of cells [2c, 2c+2) x [2r, 2r+2).
  auto terrain = voxel::open_dataset(*dir_ / "datasets/hills", std::make_shared<voxel::TileCache>(64 << 20));
  auto tile = terrain->tile(0, 0, 0);  // cells 0..127
  for (auto [pc, pr] : {std::pair{3, 4}, {40, 50}, {60, 10}}) {
    int sum = 0;
    for (int dy = 0; dy < 2; ++dy)
      for (int dx = 0; dx < 2; ++dx)
        sum += tile->color[std::size_t(2 * pr + dy) * std::size_t(tile->w) + std::size_t(2 * pc + dx)].g;
    EXPECT_NEAR(img.at(pc, pr).g, sum / 4.0, 0.51) << pc << "," << pr;
  }
  // Larger than the map: each cell covers 2 x 2 pixels (no pixel without a sample).
  auto big = c.Get("/v1/datasets/hills/preview.png?size=600");
  ASSERT_TRUE(big);
  auto up = voxel::test::decode_png_rgb(big->body);
  ASSERT_EQ(up.width, 600);
  for (auto [cx, cy] : {std::pair{0, 0}, {77, 31}, {127, 127}})
    for (int d = 0; d < 4; ++d)
      EXPECT_EQ(up.at(2 * cx + d % 2, 2 * cy + d / 2).g,
                tile->color[std::size_t(cy) * std::size_t(tile->w) + std::size_t(cx)].g)
          << cx << "," << cy;
  auto again = c.Get("/v1/datasets/hills/preview.png?size=150", {{"If-None-Match", res->get_header_value("ETag")}});
  ASSERT_TRUE(again);
  EXPECT_EQ(again->status, 304);
  expect_json_error(c.Get("/v1/datasets/hills/preview.png?size=5"), 400, "size", "too small");
  expect_json_error(c.Get("/v1/datasets/hills/preview.png?size=5000"), 400, "size", "too large");
}

TEST_F(Views, LookAtComputesHeadingAndPitchLikeTheFormula) {
  auto c = client();
  // Looking from (150, 190, 150) at (200, 140, 50) (metres = cells on hills, cell_size_m 1): the
  // look is (50 east, 50 north, 100 down), so heading atan2(50, 50) = 45 degrees and pitch
  // -atan(100 / (50 sqrt 2)) = -atan(sqrt 2) = -54.735610317245346 degrees, derived by hand.
  constexpr double kHeading = 45.0, kPitch = -54.735610317245346;
  const std::string q =
      "/v1/render?dataset=hills&x=150&y=190&alt=150&width=64&height=48&quality=fast"
      "&look_at_x=200&look_at_y=140&look_at_alt=50";
  auto res = c.Get(q.c_str());
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200) << res->body;
  auto cam = parse_json(res->get_header_value("X-Voxel-Camera"));
  EXPECT_NEAR(cam["heading"].get<double>(), kHeading, 1e-9);
  // X-Voxel-Camera has no pitch: the pitch is checked by the picture, the same as giving both
  // hand-derived angles.
  char manual[400];
  std::snprintf(
      manual, sizeof manual,
      "/v1/render?dataset=hills&x=150&y=190&alt=150&width=64&height=48&quality=fast&heading=%.17g&pitch=%.17g",
      kHeading, kPitch);
  auto by_hand = c.Get(manual);
  ASSERT_TRUE(by_hand);
  EXPECT_EQ(voxel::test::decode_png_rgb(by_hand->body).rgb, voxel::test::decode_png_rgb(res->body).rgb);
  expect_json_error(c.Get((q + "&heading=10").c_str()), 400, "heading", "look-at and heading");
  expect_json_error(c.Get("/v1/render?dataset=hills&x=1&y=1&alt=100&look_at_x=3"), 400, "look_at_y", "half a look-at");
  expect_json_error(c.Get("/v1/render?dataset=hills&x=1&y=1&alt=100&look_at_lat=3&look_at_lon=4"), 400, "look_at_lat",
                    "no georeference");
}

TEST_F(Views, ExaggerationOverHttpRaisesTheRelief) {
  auto c = client();
  auto flat = c.Get(hills_query().c_str());
  auto tall = c.Get(hills_query("&exaggeration=3").c_str());
  auto one = c.Get(hills_query("&exaggeration=1").c_str());
  ASSERT_TRUE(flat && tall && one);
  ASSERT_EQ(tall->status, 200) << tall->body;
  EXPECT_NE(voxel::test::decode_png_rgb(flat->body).rgb, voxel::test::decode_png_rgb(tall->body).rgb);
  EXPECT_EQ(flat->get_header_value("ETag"), one->get_header_value("ETag")) << "exaggeration=1 is the default";
  EXPECT_NE(flat->get_header_value("ETag"), tall->get_header_value("ETag"));
  expect_json_error(c.Get(hills_query("&exaggeration=0").c_str()), 400, "exaggeration", "zero");
}

TEST_F(Views, FlyoverVideosHaveExactlyTheFramesAsked) {
  ASSERT_EQ(sh("ffprobe -version").first, 0) << "ffprobe is not installed (scripts/deps.sh installs ffmpeg)";
  auto c = client();
  const char* spec = R"({"fps": 24, "render": {"width": 64, "height": 48, "quality": "fast", "distance": 300},
    "keyframes": [{"t": 0, "x": 150, "y": 190, "alt": 150, "pitch": -10}, {"t": 2, "x": 150, "y": 120, "alt": 160, "pitch": -10}]})";
  for (const char* format : {"mp4", "webm", "gif"}) {
    SCOPED_TRACE(format);
    auto res = c.Post((std::string("/v1/flyover?dataset=hills&frames=3-12&format=") + format).c_str(), spec,
                      "application/json");
    ASSERT_TRUE(res);
    ASSERT_EQ(res->status, 200) << res->body;
    const std::string file = *dir_ / (std::string("http.") + format);
    std::ofstream(file, std::ios::binary) << res->body;
    auto [code, text] =
        sh("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
           "stream=width,height,nb_read_frames -of csv=p=0 '" +
           file + "'");
    ASSERT_EQ(code, 0) << text;
    EXPECT_EQ(text.substr(0, text.find_first_of("\r\n")), "64,48,10") << text;
  }
  expect_json_error(c.Post("/v1/flyover?dataset=hills&format=avi", spec, "application/json"), 400, "format",
                    "bad format");
}

TEST_F(Views, DocsPageRendersTheDocumentWithTheVendoredBundle) {
  auto c = client();
  auto page = c.Get("/docs");
  ASSERT_TRUE(page);
  ASSERT_EQ(page->status, 200);
  EXPECT_NE(page->body.find("/v1/openapi.json"), std::string::npos);
  EXPECT_NE(page->body.find("/docs/redoc.standalone.js"), std::string::npos);
  EXPECT_EQ(page->body.find("http"), page->body.find("http-equiv")) << "no external URL on the page";
  auto js = c.Get("/docs/redoc.standalone.js");
  ASSERT_TRUE(js);
  ASSERT_EQ(js->status, 200);
  EXPECT_GT(js->body.size(), 500000u);
  EXPECT_NE(js->body.find("Redoc"), std::string::npos);
}

// One camera everywhere: voxel render with the same parameters as flags renders the same pixels.
TEST_F(Views, VoxelRenderWithLookAtAglAndExaggerationMatchesTheServer) {
  auto c = client();
  struct Case {
    std::string query, flags;
  };
  const Case cases[] = {
      {"x=150&y=190&alt=30&alt_ref=agl&look_at_x=160&look_at_y=60&exaggeration=2",
       "--x 150 --y 190 --alt 30 --alt-ref agl --look-at 160,60 --exaggeration 2"},
      {"x=40&y=20&alt=140&look_at_x=250&look_at_y=150&look_at_alt=20", "--x 40 --y 20 --alt 140 --look-at 250,150,20"},
  };
  for (const auto& k : cases) {
    SCOPED_TRACE(k.query);
    auto res = c.Get(("/v1/render?dataset=hills&width=96&height=64&quality=fast&" + k.query).c_str());
    ASSERT_TRUE(res);
    ASSERT_EQ(res->status, 200) << res->body;
    const std::string out = *dir_ / "cli.png";
    auto [code, text] = sh(std::string(VOXEL_BINARY) + " render --dataset " + (*dir_ / "datasets/hills") +
                           " --width 96 --height 64 --quality fast " + k.flags + " --out " + out);
    ASSERT_EQ(code, 0) << text;
    EXPECT_TRUE(voxel::test::decode_png_rgb(res->body).rgb == voxel::read_png_rgb(out).rgb)
        << "server and voxel render differ";
  }
  // Bad input is exit 2 and names the flag.
  auto [code, text] = sh(std::string(VOXEL_BINARY) + " render --dataset " + (*dir_ / "datasets/hills") +
                         " --look-at 1,2,3,4 --out " + (*dir_ / "x.png"));
  EXPECT_EQ(code, 2) << text;
  EXPECT_NE(text.find("--look-at"), std::string::npos) << text;
  std::tie(code, text) = sh(std::string(VOXEL_BINARY) + " render --dataset " + (*dir_ / "datasets/hills") +
                            " --lat 10 --lon 10 --out " + (*dir_ / "x.png"));
  EXPECT_EQ(code, 2) << text;
  EXPECT_NE(text.find("--lat"), std::string::npos) << text;
  std::tie(code, text) = sh(std::string(VOXEL_BINARY) + " render --no-such-flag");
  EXPECT_EQ(code, 2) << text;
}
