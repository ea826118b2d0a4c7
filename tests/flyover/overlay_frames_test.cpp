// Flyovers with overlays (issue 29): a spec's labels, north arrow, scale bar and title on its
// frames, the same through `voxel flyover` and POST /v1/flyover; the overlays' font (a spec's
// render.font in the CLI, the server's output.font, `voxel render --font`) and its errors; labels
// from a GeoJSON file. Positions come from the camera contract, not from the overlay library: the
// orbit looks at the label's point, so the point projects at the image's centre in every frame.
#include <gtest/gtest.h>

#include <GeographicLib/TransverseMercator.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "http_fixture.hpp"
#include "support/run_command.hpp"
#include "voxel/core/error.hpp"

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

constexpr double kCell = 30;                // metres
constexpr double kLat = 60.0, kLon = 17.9;  // the centre cell (150, 100), UTM 33N
constexpr int kW = 320, kH = 240;
constexpr int kUnit = 9;  // the overlays' unit at 240 rows: max(9, 240 / 32) (overlay/src/draw.cpp)
const std::string kSerif = "/usr/share/fonts/truetype/dejavu/DejaVuSerif.ttf";  // fonts-dejavu-core

// Flat ground at 0 m and a wall 100 m high just south of the centre: from the south the wall
// stands between a camera 100 m up and the centre, from the north it is behind it.
double ridge_m(double x, double y) { return x >= 120 && x < 180 && y >= 106 && y < 110 ? 100 : 0; }

// UTM easting/northing of the dataset's cell (x, y) and the grid convergence there (GeographicLib).
double convergence_at_cell(double x, double y) {
  double e = 0, n = 0, gamma = 0, k = 0;
  GeographicLib::TransverseMercator::UTM().Forward(15, kLat, kLon, e, n, gamma, k);
  double lat = 0, lon = 0;
  GeographicLib::TransverseMercator::UTM().Reverse(15, e + (x - 150) * kCell, n - (y - 100) * kCell, lat, lon, gamma,
                                                   k);
  return gamma;
}

// One turn at 60 cells around the centre, 100 m up, looking at the centre's ground (0 m), frames
// every 45 degrees of bearing (fps 2 over 4 s: 9 frames, the last the first again).
json orbit_spec(const json& overlays) {
  json render = {{"width", kW}, {"height", kH}, {"quality", "fast"}, {"distance", 400}, {"curvature", false}};
  for (auto it = overlays.begin(); it != overlays.end(); ++it) render[it.key()] = it.value();
  return {{"fps", 2},
          {"render", render},
          {"path",
           {{"type", "orbit"},
            {"center", {{"x", 150}, {"y", 100}}},
            {"radius_m", 60 * kCell},
            {"alt", 100},
            {"start_deg", 180},
            {"turns", 1},
            {"duration", 4},
            {"look_at", {{"alt", 0}, {"alt_ref", "msl"}}}}}};
}

const json kOverlays = {
    {"labels", json::array({"Mark@60,17.9"})}, {"north_arrow", true}, {"scale_bar", true}, {"title", "Ridge"}};

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_file(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

const std::uint8_t* px(const voxel::Image& im, int x, int y) { return &im.rgb[(std::size_t(y) * im.width + x) * 3]; }

bool changed(const voxel::Image& a, const voxel::Image& b, int x, int y) {
  const std::uint8_t *p = px(a, x, y), *q = px(b, x, y);
  return p[0] != q[0] || p[1] != q[1] || p[2] != q[2];
}

// Overlay ink: a pixel the overlay changed to near white (the terrain's blue stays below 90).
bool ink(const voxel::Image& drawn, const voxel::Image& plain, int x, int y) {
  const std::uint8_t* p = px(drawn, x, y);
  return changed(drawn, plain, x, y) && p[0] >= 230 && p[1] >= 230 && p[2] >= 230;
}

// Where the furniture goes on a 320 x 240 frame (overlay/src/draw.cpp): the title top centre, the
// arrow top right (centre (W - 2u, 3.5u + 1.5u) under a title), the scale bar bottom left.
bool in_title(int x, int y) { return y < 2 * kUnit + 6 && std::abs(x - kW / 2) < 60; }
bool in_arrow(int x, int y) { return x >= kW - 6 * kUnit && y < 10 * kUnit; }
bool in_scale_bar(int x, int y) { return x < kW / 2 && y >= kH - 5 * kUnit; }

// The arrow's direction, degrees clockwise from the image's up: the "N" beyond its tip (radius
// 2.4 units), the centroid of what the overlay changed (the 9 px glyph and its halo) between
// 1.5 units + 4 px (past the arrow's edge) and 4 units from the centre.
double arrow_deg(const voxel::Image& drawn, const voxel::Image& plain) {
  const double cx = kW - 2.0 * kUnit, cy = 5.0 * kUnit;
  double sx = 0, sy = 0;
  int n = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const double r = std::hypot(x + 0.5 - cx, y + 0.5 - cy);
      if (r > 1.5 * kUnit + 4 && r < 4 * kUnit && changed(drawn, plain, x, y))
        sx += x + 0.5 - cx, sy += y + 0.5 - cy, ++n;
    }
  EXPECT_GT(n, 20) << "no N drawn";
  return std::atan2(sx, -sy) * 180 / M_PI;
}

double wrap_deg(double a) {
  a = std::fmod(a, 360.0);
  if (a <= -180) a += 360;
  if (a > 180) a -= 360;
  return a;
}

class FlyoverOverlay : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new voxel::test::TempDir();
    double e = 0, n = 0, gamma = 0, k = 0;
    GeographicLib::TransverseMercator::UTM().Forward(15, kLat, kLon, e, n, gamma, k);
    voxel::test::GeneratedDataset spec;
    spec.cell_size_m = kCell;
    spec.height_m = ridge_m;
    spec.max_m = 100;
    spec.extra = {{"crs", {{"wkt", "EPSG:32633"}, {"epsg", 32633}}},
                  {"geotransform", {e + 500000 - 150 * kCell, kCell, 0, n + 100 * kCell, 0, -kCell}}};
    fs::create_directories(*dir_ / "datasets");
    voxel::test::write_generated_dataset(*dir_ / "datasets/ridge", spec);
    server_ = new voxel::test::LiveServer(voxel::test::test_config(*dir_ / "datasets"));
  }
  static void TearDownTestSuite() {
    delete server_;
    delete dir_;
  }

  // `voxel flyover` of the spec into a fresh folder: the exit code and what it printed.
  static std::pair<int, std::string> cli_flyover(const json& spec, const std::string& name) {
    const std::string path = *dir_ / (name + ".json");
    write_file(path, spec.dump());
    return voxel::test::run_command(std::string(VOXEL_BINARY) + " flyover " + path + " --dataset " +
                                    *dir_ / "datasets/ridge" + " --out " + *dir_ / name + " -q");
  }
  static voxel::Image cli_frame(const std::string& name, int k) {
    return voxel::test::decode_png_rgb(read_file(*dir_ / name + "/" + frame_name(k)));
  }
  static std::string frame_name(int k) {
    char t[32];
    std::snprintf(t, sizeof t, "frame_%05d.png", k);
    return t;
  }
  // POST /v1/flyover of the spec (a ZIP of PNG frames), kept as a file for unzip.
  static httplib::Result post(voxel::test::LiveServer& server, const json& spec) {
    auto c = server.client();
    c.set_read_timeout(60);
    return c.Post("/v1/flyover?dataset=ridge", spec.dump(), "application/json");
  }
  static voxel::Image zip_frame(const std::string& zip, int k) {
    const auto [code, bytes] = voxel::test::run_command("unzip -p " + zip + " " + frame_name(k));
    EXPECT_EQ(code, 0) << zip << " " << frame_name(k);
    return voxel::test::decode_png_rgb(bytes);
  }

  static voxel::test::TempDir* dir_;
  static voxel::test::LiveServer* server_;
};
voxel::test::TempDir* FlyoverOverlay::dir_ = nullptr;
voxel::test::LiveServer* FlyoverOverlay::server_ = nullptr;

TEST_F(FlyoverOverlay, FramesCarryTheOverlaysThroughTheCliAndHttp) {
  const auto [plain_code, plain_text] = cli_flyover(orbit_spec(json::object()), "plain");
  ASSERT_EQ(plain_code, 0) << plain_text;
  const auto [code, text] = cli_flyover(orbit_spec(kOverlays), "drawn");
  ASSERT_EQ(code, 0) << text;
  const json frames = voxel::test::parse_json(read_file(*dir_ / "drawn/frames.json"))["frames"];
  ASSERT_EQ(frames.size(), 9u);

  // Frame k: the camera at bearing 180 + 45 k from the centre, heading 45 k. Visible from the
  // west (2), north-west (3) and north (4); behind the wall from the south (0) and south-west (1).
  for (int k : {0, 1, 2, 3, 4}) {
    SCOPED_TRACE("frame " + std::to_string(k));
    const voxel::Image drawn = cli_frame("drawn", k), plain = cli_frame("plain", k);
    ASSERT_EQ(drawn.width, kW);
    ASSERT_EQ(drawn.height, kH);
    int title = 0, bar = 0, near_point = 0, leader = 0, elsewhere = 0;
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        if (in_title(x, y)) title += ink(drawn, plain, x, y);
        if (in_scale_bar(x, y)) bar += ink(drawn, plain, x, y);
        if (std::abs(x + 0.5 - kW / 2.0) <= 2 && std::abs(y + 0.5 - kH / 2.0) <= 2)
          near_point += ink(drawn, plain, x, y);
        // The leader line: three units straight up from the point.
        if (std::abs(x + 0.5 - kW / 2.0) <= 1.5 && y < kH / 2 - 2 && y >= kH / 2 - 3 * kUnit + 2)
          leader += ink(drawn, plain, x, y);
        if (!in_title(x, y) && !in_arrow(x, y) && !in_scale_bar(x, y)) elsewhere += changed(drawn, plain, x, y);
      }
    EXPECT_GT(title, 10) << "the title";
    EXPECT_GT(bar, 30) << "the scale bar";
    if (k >= 2) {
      EXPECT_GT(near_point, 2) << "the label's point mark within 2 px of its projection (W/2, H/2)";
      EXPECT_GE(leader, 3 * kUnit - 6) << "the leader line above it";
    } else {
      EXPECT_EQ(elsewhere, 0) << "the label is behind the wall: nothing is drawn outside the furniture";
    }
    // The arrow to true north, -(heading + convergence) from the image's up; the heading turns 45
    // degrees a frame. The N's centroid, 22 px from the arrow's centre, is off its direction by the
    // glyph's shape and pixels: measured -2.2 to +2.5 degrees over frames 0-4, bound 4.
    const double heading = frames[k]["camera"]["heading"].get<double>();
    EXPECT_NEAR(wrap_deg(heading), wrap_deg(45.0 * k), 1e-6);
    const double gamma =
        convergence_at_cell(frames[k]["camera"]["x"].get<double>(), frames[k]["camera"]["y"].get<double>());
    EXPECT_NEAR(wrap_deg(arrow_deg(drawn, plain) + heading + gamma), 0, 4) << "heading " << heading;
  }

  // The same frames over HTTP, pixel for pixel.
  auto res = post(*server_, orbit_spec(kOverlays));
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200) << res->body;
  EXPECT_EQ(res->get_header_value("Content-Type"), "application/zip");
  const std::string zip = *dir_ / "drawn.zip";
  write_file(zip, res->body);
  for (int k = 0; k < 9; ++k) {
    const voxel::Image http = zip_frame(zip, k), cli = cli_frame("drawn", k);
    EXPECT_EQ(http.rgb, cli.rgb) << "frame " << k << ": POST /v1/flyover and voxel flyover differ";
  }
}

TEST_F(FlyoverOverlay, ASpecFontDrawsTheTextsInTheCli) {
  json overlays = kOverlays;
  const auto [code, text] = cli_flyover(orbit_spec(overlays), "sans");
  ASSERT_EQ(code, 0) << text;
  overlays["font"] = kSerif;
  const auto [serif_code, serif_text] = cli_flyover(orbit_spec(overlays), "serif");
  ASSERT_EQ(serif_code, 0) << serif_text;
  const voxel::Image sans = cli_frame("sans", 4), serif = cli_frame("serif", 4);
  int title = 0, bottom_right = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      if (in_title(x, y)) title += changed(sans, serif, x, y);
      if (x >= kW / 2 && y >= kH / 2 && !in_arrow(x, y)) bottom_right += changed(sans, serif, x, y);
    }
  EXPECT_GT(title, 20) << "the title in DejaVu Serif is not the one in DejaVu Sans";
  EXPECT_EQ(bottom_right, 0) << "the font changes the texts only";
  const std::string frames_json = read_file(*dir_ / "serif/frames.json");
  EXPECT_NE(frames_json.find(kSerif), std::string::npos) << "frames.json records the spec with its font";
}

TEST_F(FlyoverOverlay, AMissingOrNonFontFileIsExit2NamingTheFieldAndTheFile) {
  const std::string not_a_font = *dir_ / "not_a_font.ttf";
  write_file(not_a_font, "{\"this is\": \"JSON, not a font\"}");
  const struct {
    std::string font, says;
  } cases[] = {{"/nonexistent/Font.ttf", "not found"}, {not_a_font, "not a font"}, {dir_->path(), "not found"}};
  for (const auto& c : cases) {
    json overlays = kOverlays;
    overlays["font"] = c.font;
    const auto [code, text] = cli_flyover(orbit_spec(overlays), "bad_font");
    EXPECT_EQ(code, 2) << c.font << "\n" << text;
    EXPECT_NE(text.find("/render/font"), std::string::npos) << text;
    EXPECT_NE(text.find(c.font), std::string::npos) << text;
    EXPECT_NE(text.find(c.says), std::string::npos) << text;
    EXPECT_FALSE(fs::exists(*dir_ / "bad_font/frame_00000.png")) << "found before any frame renders";
  }
  // Without overlays the font is not opened (nothing draws text), as in `voxel render --font`.
  json none = orbit_spec(json::object());
  none["render"]["font"] = "/nonexistent/Font.ttf";
  EXPECT_EQ(cli_flyover(none, "unused_font").first, 0);
  // Not a path: the table's text rule.
  json empty = kOverlays;
  empty["font"] = "";
  const auto [empty_code, empty_text] = cli_flyover(orbit_spec(empty), "empty_font");
  EXPECT_EQ(empty_code, 2) << empty_text;
  EXPECT_NE(empty_text.find("/render/font"), std::string::npos) << empty_text;
}

TEST_F(FlyoverOverlay, TheServerDrawsInItsOutputFontAndRefusesASpecFont) {
  json overlays = kOverlays;
  overlays["font"] = kSerif;
  voxel::test::expect_json_error(post(*server_, orbit_spec(overlays)), 400, "/render/font", "a spec's font");
  // GET /v1/render has no font parameter either.
  auto c = server_->client();
  voxel::test::expect_json_error(c.Get(("/v1/render?dataset=ridge&x=150&y=160&alt=100&title=T&font=" + kSerif).c_str()),
                                 400, "font", "font=");

  // A server configured with DejaVu Serif draws a flyover's texts as voxel flyover does with
  // render.font DejaVu Serif.
  voxel::ServerConfig config = voxel::test::test_config(*dir_ / "datasets");
  config.output.font = kSerif;
  voxel::test::LiveServer serif_server(config);
  auto res = post(serif_server, orbit_spec(kOverlays));
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200) << res->body;
  const std::string zip = *dir_ / "serif_server.zip";
  write_file(zip, res->body);
  const auto [code, text] = cli_flyover(orbit_spec(overlays), "serif_cli");
  ASSERT_EQ(code, 0) << text;
  for (int k : {0, 4}) EXPECT_EQ(zip_frame(zip, k).rgb, cli_frame("serif_cli", k).rgb) << "frame " << k;
}

TEST_F(FlyoverOverlay, AServerWhoseOutputFontIsMissingDoesNotStart) {
  voxel::ServerConfig config = voxel::test::test_config(*dir_ / "datasets");
  config.output.font = "/nonexistent/Font.ttf";
  try {
    voxel::RenderServer server(config, nullptr);
    FAIL() << "a server with a missing font started";
  } catch (const voxel::Error& e) {
    EXPECT_EQ(e.subject(), "output.font");
    EXPECT_NE(std::string(e.what()).find("/nonexistent/Font.ttf"), std::string::npos) << e.what();
  }
  // `voxel serve` with that config: exit 2 (bad input, before any work), naming the key and file.
  const std::string cfg = *dir_ / "bad_font_config.json";
  write_file(cfg, json{{"bind", "127.0.0.1"},
                       {"port", 0},
                       {"datasets", *dir_ / "datasets"},
                       {"output", {{"font", "/nonexistent/Font.ttf"}}}}
                      .dump());
  const std::string err = *dir_ / "serve_err.txt";
  voxel::test::ChildProcess serve({VOXEL_BINARY, "serve", "--config", cfg}, {}, err);
  EXPECT_EQ(serve.wait(std::chrono::seconds(20)).value_or(-1), 2);
  const std::string said = read_file(err);
  EXPECT_NE(said.find("output.font"), std::string::npos) << said;
  EXPECT_NE(said.find("/nonexistent/Font.ttf"), std::string::npos) << said;
}

// `voxel render`: --font draws the texts in that font; a file that is no font is exit 2 naming
// --font and the file; --labels FILE.geojson places the same label as --label.
TEST_F(FlyoverOverlay, VoxelRenderTakesAFontAndAGeoJsonLabelFile) {
  const std::string base = std::string(VOXEL_BINARY) + " render --dataset " + *dir_ / "datasets/ridge" +
                           " --x 150 --y 40 --alt 100 --look-at 150,100,0 --curvature off --width 320 --height 240"
                           " --quality fast --title Ridge --out ";
  auto render = [&](const std::string& name, const std::string& extra) {
    const auto [code, text] = voxel::test::run_command(base + *dir_ / name + " " + extra);
    EXPECT_EQ(code, 0) << extra << "\n" << text;
    return voxel::test::decode_png_rgb(read_file(*dir_ / name));
  };
  const voxel::Image sans = render("sans.png", ""), serif = render("serif.png", "--font " + kSerif);
  EXPECT_NE(sans.rgb, serif.rgb);
  const std::string not_a_font = *dir_ / "not_a_font.otf";
  write_file(not_a_font, "not a font");
  const auto [code, text] = voxel::test::run_command(base + *dir_ / "x.png --font " + not_a_font);
  EXPECT_EQ(code, 2) << text;
  EXPECT_NE(text.find("--font"), std::string::npos) << text;
  EXPECT_NE(text.find(not_a_font), std::string::npos) << text;

  const std::string geojson = *dir_ / "mark.geojson";
  write_file(geojson, R"({"type": "FeatureCollection", "features": [{"type": "Feature", "properties": {"name": "Mark"},
      "geometry": {"type": "Point", "coordinates": [17.9, 60]}}]})");
  const voxel::Image flag = render("flag.png", "--label Mark@60,17.9"),
                     file = render("file.png", "--labels " + geojson);
  EXPECT_NE(flag.rgb, sans.rgb) << "the label is drawn";
  EXPECT_EQ(file.rgb, flag.rgb) << "a GeoJSON point with a name is the same label as --label NAME@LAT,LON";
}

}  // namespace
