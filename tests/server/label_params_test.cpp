// Overlay parameters (issue 29) over HTTP and in `voxel render`: bad label texts and coordinates,
// too many labels, bad booleans and titles are 400 / exit 2 naming the parameter; good ones draw.
#include <gtest/gtest.h>
#include <GeographicLib/TransverseMercator.hpp>

#include <fstream>
#include <string>

#include "http_fixture.hpp"
#include "support/run_command.hpp"
#include "voxel/config/config.hpp"
#include "voxel/overlay/overlay.hpp"

namespace {

constexpr double kCell = 30;  // metres
constexpr double kLat = 60.0, kLon = 17.9;

// A 300 x 200 UTM 33N dataset (30 m cells) centred on (kLat, kLon), and an ungeoreferenced one.
class LabelParams : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new voxel::test::TempDir();
    double e = 0, n = 0, gamma = 0, k = 0;
    GeographicLib::TransverseMercator::UTM().Forward(15, kLat, kLon, e, n, gamma, k);
    std::filesystem::create_directories(*dir_ / "datasets");
    voxel::test::write_generated_dataset(*dir_ / "datasets/utm",
                                         voxel::test::utm33_dataset(kCell, e + 500000 - 150 * kCell, n + 100 * kCell));
    voxel::test::write_generated_dataset(*dir_ / "datasets/plain");
    server_ = new voxel::test::LiveServer(voxel::test::test_config(*dir_ / "datasets"));
  }
  static void TearDownTestSuite() {
    delete server_;
    delete dir_;
  }
  static std::string query(const std::string& extra, const std::string& dataset = "utm") {
    return "/v1/render?dataset=" + dataset + "&x=150&y=190&alt=300&pitch=-20&width=160&height=120&quality=fast" + extra;
  }
  static voxel::test::TempDir* dir_;
  static voxel::test::LiveServer* server_;
};
voxel::test::TempDir* LabelParams::dir_ = nullptr;
voxel::test::LiveServer* LabelParams::server_ = nullptr;

const std::string kGood = "Peak@60,17.9";

TEST_F(LabelParams, BadOverlayParametersAre400NamingTheParameter) {
  auto c = server_->client();
  const std::string long_text(65, 'a');
  std::string many;
  for (int i = 0; i < 33; ++i) many += "&label=P" + std::to_string(i) + "@60,17.9";
  const struct {
    std::string extra, param;
  } cases[] = {{"&label=Peak", "label"},
               {"&label=Peak@60", "label"},
               {"&label=Peak@x,17.9", "label"},
               {"&label=Peak@95,17.9", "label"},
               {"&label=Peak@60,181", "label"},
               {"&label=@60,17.9", "label"},
               {"&label=Pe%01ak@60,17.9", "label"},
               {"&label=Pe%0Aak@60,17.9", "label"},
               {"&label=%FF%FE@60,17.9", "label"},
               {"&label=" + long_text + "@60,17.9", "label"},
               {many, "label"},
               {"&north_arrow=yes", "north_arrow"},
               {"&scale_bar=1", "scale_bar"},
               {"&title=" + std::string(121, 't'), "title"},
               {"&title=a%09b", "title"}};
  for (const auto& k : cases) voxel::test::expect_json_error(c.Get(query(k.extra).c_str()), 400, k.param, k.extra);
  // A dataset without a georeference cannot place latitude/longitude.
  voxel::test::expect_json_error(c.Get(query("&label=" + kGood, "plain").c_str()), 400, "label", "plain dataset");
}

TEST_F(LabelParams, OverlaysDrawOverTheRender) {
  auto c = server_->client();
  auto plain = c.Get(query("").c_str());
  auto drawn = c.Get(query("&label=Peak@60,17.9&north_arrow=true&scale_bar=true&title=Hills").c_str());
  ASSERT_TRUE(plain && drawn);
  ASSERT_EQ(plain->status, 200) << plain->body;
  ASSERT_EQ(drawn->status, 200) << drawn->body;
  EXPECT_NE(plain->get_header_value("ETag"), drawn->get_header_value("ETag"));
  const auto a = voxel::test::decode_png_rgb(plain->body), b = voxel::test::decode_png_rgb(drawn->body);
  ASSERT_EQ(a.rgb.size(), b.rgb.size());
  std::size_t changed = 0;
  for (std::size_t i = 0; i < a.rgb.size(); i += 3) changed += a.rgb[i] != b.rgb[i] || a.rgb[i + 1] != b.rgb[i + 1];
  EXPECT_GT(changed, 200u);                  // text, bar, arrow: hundreds of pixels
  EXPECT_LT(changed, a.rgb.size() / 3 / 2);  // but not the view
  // false is the default: the same image and ETag as none.
  auto off = c.Get(query("&north_arrow=false&scale_bar=false").c_str());
  ASSERT_TRUE(off);
  EXPECT_EQ(off->body, plain->body);
}

TEST_F(LabelParams, TheDefaultFontIsTheConfigDefault) {
  EXPECT_EQ(voxel::ServerConfig{}.output.font, voxel::overlay::kDefaultFont);
}

// `voxel render`: the same refusals, exit 2 naming the flag; a good set renders (exit 0).
TEST_F(LabelParams, CliRefusesBadOverlayFlagsWithExit2) {
  const std::string base = std::string(VOXEL_BINARY) + " render --dataset " + *dir_ / "datasets/utm" +
                           " --x 150 --y 190 --alt 300 --pitch -20 --width 64 --height 48 --quality fast --out " +
                           *dir_ / "cli.png";
  const std::string geojson = *dir_ / "bad.geojson";
  {
    std::ofstream f(geojson);
    f << R"({"type": "FeatureCollection", "features": [{"type": "Feature", "geometry": {"type": "Point",
          "coordinates": [17.9, 60]}, "properties": {"title": "no name"}}]})";
  }
  const struct {
    std::string args, names;
  } cases[] = {{"--label Peak", "--label"},
               {"--label Peak@95,17.9", "--label"},
               {"--label 'Peak@60,abc'", "--label"},
               {"--label \"$(printf 'Pe\\001ak@60,17.9')\"", "--label"},
               {"--label " + std::string(65, 'a') + "@60,17.9", "--label"},
               {"--labels " + geojson, "--labels"},
               {"--labels /nonexistent.geojson", "--labels"},
               {"--title \"$(printf 'a\\tb')\"", "--title"},
               {"--title x --font /nonexistent/font.ttf", "/nonexistent/font.ttf"}};
  for (const auto& k : cases) {
    const auto [code, text] = voxel::test::run_command(base + " " + k.args);
    EXPECT_EQ(code, 2) << k.args << "\n" << text;
    EXPECT_NE(text.find(k.names), std::string::npos) << k.args << "\n" << text;
  }
  const auto [bad_map, map_text] = voxel::test::run_command(
      std::string(VOXEL_BINARY) + " render --dataset " + *dir_ / "datasets/plain" +
      " --x 150 --y 190 --alt 300 --width 32 --height 24 --out " + *dir_ / "p.png --label " + kGood);
  EXPECT_EQ(bad_map, 2) << map_text;
  EXPECT_NE(map_text.find("--label"), std::string::npos) << map_text;
  const std::string good = *dir_ / "good.geojson";
  {
    std::ofstream f(good);
    f << R"({"type": "FeatureCollection", "features": [{"type": "Feature", "geometry": {"type": "Point",
          "coordinates": [17.9, 60]}, "properties": {"name": "Peak"}}]})";
  }
  const auto [ok, ok_text] = voxel::test::run_command(base + " --label " + kGood + " --labels " + good +
                                                      " --north-arrow --scale-bar --title Hills");
  EXPECT_EQ(ok, 0) << ok_text;
}

}  // namespace
