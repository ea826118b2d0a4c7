// The scene parameters of issue 10 over HTTP, against a real server on 127.0.0.1: sea_level and
// water (water exactly where the terrain is below the sea level), curvature and refraction (on by
// default for a georeferenced dataset, visible at long distance), their ETags and their 400s.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "http_fixture.hpp"
#include "support/flood_check.hpp"

using voxel::test::expect_json_error;
using voxel::test::hills_query;
using voxel::test::hills_terrain;
using voxel::test::water_hued;

namespace {

// A georeferenced copy of the hills with 1 km cells (300 x 200 km, UTM 33N): the Earth's curve
// drops the ground 0.68 km at 100 km, far more than the 120 m of relief.
constexpr double kKmCell = 1000;

voxel::Image get_png(httplib::Client& c, const std::string& q) {
  auto r = c.Get(q.c_str());
  EXPECT_TRUE(r) << q;
  if (!r) return {};
  EXPECT_EQ(r->status, 200) << q << ": " << r->body;
  return voxel::test::decode_png_rgb(r->body);
}

}  // namespace

class SceneParams : public voxel::test::HttpSuite {
 protected:
  static void SetUpTestSuite() {
    HttpSuite::SetUpTestSuite();
    voxel::test::write_generated_dataset(*dir_ / "datasets/wide", voxel::test::utm33_dataset(kKmCell, 350000, 6800000));
  }
};

TEST_F(SceneParams, WaterIsWhereTheTerrainIsBelowTheSeaLevelAndNowhereElse) {
  auto c = client();
  for (const std::string quality : {"reference", "fast"}) {
    SCOPED_TRACE(quality);
    std::string base = hills_query();
    base.replace(base.find("quality=fast"), 12, "quality=" + quality);
    const voxel::Image dry = get_png(c, base);
    const voxel::Image wet = get_png(c, base + "&sea_level=60&water=FF00FF");
    const auto n = voxel::test::check_flooding(dry, wet, 60, quality == "reference");
    // The view holds all three, so each expectation was really exercised.
    EXPECT_GT(n.below, 200);
    EXPECT_GT(n.above, 200);
    EXPECT_GT(n.unchanged_other, 50);
  }
}

TEST_F(SceneParams, ASeaBelowTheTerrainChangesNothingAndOneAboveFloodsIt) {
  auto c = client();
  const voxel::Image dry = get_png(c, hills_query());
  // No terrain pixel changes (beyond the map's edge the sea goes on: sky there may be water).
  const auto low = voxel::test::check_flooding(dry, get_png(c, hills_query("&sea_level=-5&water=FF00FF")), -5, true);
  EXPECT_EQ(low.below, 0);
  EXPECT_GT(low.above, 200);
  const voxel::Image flooded = get_png(c, hills_query("&sea_level=500&water=FF00FF"));
  int terrain_pixels = 0;
  for (int y = 0; y < dry.height; ++y)
    for (int x = 0; x < dry.width; ++x)
      if (hills_terrain(dry.pixel(x, y))) {
        ++terrain_pixels;
        EXPECT_TRUE(water_hued(flooded.pixel(x, y))) << x << "," << y;
      }
  EXPECT_GT(terrain_pixels, 1000);
  // Deeper water is darker: at 500 m every depth is >= 380 m, so near the 40 % floor.
  const voxel::Image shallow = get_png(c, hills_query("&sea_level=121&water=FF00FF"));
  EXPECT_LT(flooded.pixel(48, 63)[0], shallow.pixel(48, 63)[0]);
}

TEST_F(SceneParams, EtagChangesWithSeaLevelAndWater) {
  auto c = client();
  auto tag = [&](const std::string& extra) {
    auto r = c.Get(hills_query(extra).c_str());
    EXPECT_TRUE(r && r->status == 200) << extra;
    return r ? r->get_header_value("ETag") : std::string();
  };
  const std::string plain = tag(""), sea = tag("&sea_level=60"), sea2 = tag("&sea_level=61"),
                    magenta = tag("&sea_level=60&water=FF00FF");
  EXPECT_NE(plain, sea);
  EXPECT_NE(sea, sea2);
  EXPECT_NE(sea, magenta);
  EXPECT_EQ(sea, tag("&sea_level=6e1"));                  // the same number spelled otherwise
  EXPECT_EQ(sea, tag("&sea_level=60&water=1E5082"));      // the default colour given
  EXPECT_EQ(magenta, tag("&water=ff00ff&sea_level=60"));  // case and order do not matter
  EXPECT_NE(plain, tag("&curvature=off"));
  EXPECT_NE(plain, tag("&refraction=0.2"));
  EXPECT_EQ(plain, tag("&refraction=0.13"));  // the default K
}

TEST_F(SceneParams, BadValuesAre400NamingTheParameter) {
  auto c = client();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"&sea_level=abc", "sea_level"},   {"&sea_level=1e8", "sea_level"},    {"&sea_level=-2e6", "sea_level"},
      {"&sea_level=nan", "sea_level"},   {"&sea_level=inf", "sea_level"},    {"&sea_level=", "sea_level"},
      {"&water=12345", "water"},         {"&water=GG0000", "water"},         {"&water=%23FF00FF00", "water"},
      {"&curvature=yes", "curvature"},   {"&curvature=ON", "curvature"},     {"&curvature=", "curvature"},
      {"&refraction=1", "refraction"},   {"&refraction=-1.5", "refraction"}, {"&refraction=x", "refraction"},
      {"&refraction=nan", "refraction"},
  };
  for (const auto& [extra, param] : cases) expect_json_error(c.Get(hills_query(extra).c_str()), 400, param, extra);
  // The edges of the domains are accepted: K = -1 (closed), a sea level of -1e6 and 1e7 m.
  for (const std::string ok : {"&refraction=-1", "&sea_level=-1e6", "&sea_level=1e7&water=%23ff00ff"}) {
    auto r = c.Get(hills_query(ok).c_str());
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200) << ok << ": " << r->body;
  }
}

TEST_F(SceneParams, CurvatureIsOnByDefaultForAGeoreferencedDatasetAndShowsAtLongDistance) {
  auto c = client();
  // From 130 m over the 120 m hills, looking north along 190 km of terrain through a 2 degree
  // fov (F = 4583 pixels): the sea horizon's dip from 130 m, 0.37 degree, is ~ 30 rows.
  const std::string q =
      "/v1/render?dataset=wide&x=150&y=198&alt=130&heading=0&pitch=0&fov=2&width=160&height=120"
      "&distance=195&quality=fast&sky=0000FF";
  const voxel::Image on_default = get_png(c, q), on = get_png(c, q + "&curvature=on"),
                     off = get_png(c, q + "&curvature=off");
  EXPECT_EQ(on_default.rgb, on.rgb);
  EXPECT_NE(on.rgb, off.rgb);
  // The curve hides the far terrain: below the horizon (row 60) sky shows with it on.
  auto sky_pixels = [](const voxel::Image& img) {
    int n = 0;
    for (int y = img.height / 2; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) n += img.pixel(x, y)[0] == 0 && img.pixel(x, y)[1] == 0;
    return n;
  };
  EXPECT_GT(sky_pixels(on), sky_pixels(off) + 100);
  // A stronger refraction (K nearer 1) flattens the Earth again: between on and off.
  const voxel::Image refracted = get_png(c, q + "&refraction=0.7");
  EXPECT_LT(sky_pixels(refracted), sky_pixels(on));
  EXPECT_GT(sky_pixels(refracted), sky_pixels(off));
  // With curvature off, K changes nothing.
  EXPECT_EQ(get_png(c, q + "&curvature=off&refraction=0.7").rgb, off.rgb);
}

TEST_F(SceneParams, CurvatureIsOffByDefaultForADatasetWithoutACrs) {
  auto c = client();
  // The hills have no CRS: the default is off, and `on` with 1 m cells bends 300 m by 6 mm.
  const std::string q =
      "/v1/render?dataset=hills&x=150&y=190&alt=125&heading=0&pitch=0&width=96&height=64&quality=fast&distance=300";
  EXPECT_EQ(get_png(c, q).rgb, get_png(c, q + "&curvature=off").rgb);
  auto on = c.Get((q + "&curvature=on").c_str());
  ASSERT_TRUE(on);
  EXPECT_EQ(on->status, 200) << on->body;
}

namespace {

// The first PNG in a body (a flyover ZIP stores its frames uncompressed): signature to IEND + CRC.
voxel::Image first_png_in(const std::string& body) {
  const auto begin = body.find("\x89PNG");
  const auto iend = body.find("IEND", begin == std::string::npos ? 0 : begin);
  EXPECT_NE(begin, std::string::npos);
  EXPECT_NE(iend, std::string::npos);
  if (begin == std::string::npos || iend == std::string::npos) return {};
  return voxel::test::decode_png_rgb(body.substr(begin, iend + 8 - begin));
}

std::string flyover_spec(const std::string& render_extra) {
  return R"({"frame_count": 2, "render": {"width": 48, "height": 32, "quality": "fast", "distance": 300)" +
         render_extra + R"(}, "keyframes": [{"t": 0, "x": 150, "y": 190, "alt": 150, "heading": 0, "pitch": -20},
         {"t": 1, "x": 150, "y": 150, "alt": 150, "heading": 0, "pitch": -20}]})";
}

}  // namespace

TEST_F(SceneParams, FlyoverSpecsTakeTheSceneParameters) {
  auto c = client();
  auto dry = c.Post("/v1/flyover?dataset=hills", flyover_spec(""), "application/json");
  auto wet =
      c.Post("/v1/flyover?dataset=hills",
             flyover_spec(R"(, "sea_level": 121, "water": [255, 0, 255], "curvature": "off", "refraction": 0.2)"),
             "application/json");
  ASSERT_TRUE(dry && wet);
  ASSERT_EQ(dry->status, 200) << dry->body;
  ASSERT_EQ(wet->status, 200) << wet->body;
  const voxel::Image a = first_png_in(dry->body), b = first_png_in(wet->body);
  ASSERT_EQ(a.width, 48);
  ASSERT_EQ(b.width, 48);
  // A sea above the highest hill: the ground below the camera is water, which it was not.
  EXPECT_TRUE(hills_terrain(a.pixel(24, 31)));
  EXPECT_TRUE(water_hued(b.pixel(24, 31)));
  // Bad values are 400s naming the field's JSON pointer.
  for (const auto& [extra, pointer] :
       std::vector<std::pair<std::string, std::string>>{{R"(, "sea_level": 1e8)", "/render/sea_level"},
                                                        {R"(, "water": "FF00FF")", "/render/water"},
                                                        {R"(, "curvature": "maybe")", "/render/curvature"},
                                                        {R"(, "refraction": 1)", "/render/refraction"}})
    expect_json_error(c.Post("/v1/flyover?dataset=hills", flyover_spec(extra), "application/json"), 400, pointer,
                      extra);
}
