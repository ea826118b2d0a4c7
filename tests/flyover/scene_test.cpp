// The scene settings of issue 10 in a flyover spec (render.sea_level, water, curvature,
// refraction): checked with the HTTP parameters' domains and named by pointer, carried into the
// plan's scene (with the Earth radius of the dataset's CRS), rendered, and part of the frame hashes.
#include <gtest/gtest.h>

#include "flyover_test_util.hpp"
#include "voxel/core/error.hpp"
#include "voxel/flyover/flyover.hpp"
#include "voxel/ingest/georef.hpp"

using nlohmann::json;

namespace {

// Looking down over the rough terrain (0..650 m) from 1000 m.
json spec_with(const json& render_extra) {
  json s = {
      {"frame_count", 2},
      {"render", {{"width", 64}, {"height", 40}, {"quality", "fast"}, {"distance", 400}}},
      {"keyframes", json::array({{{"t", 0}, {"x", 100}, {"y", 100}, {"alt", 1000}, {"heading", 0}, {"pitch", -30}},
                                 {{"t", 1}, {"x", 100}, {"y", 60}, {"alt", 1000}, {"heading", 0}, {"pitch", -30}}})}};
  s["render"].update(render_extra);
  return s;
}

std::string error_of(const json& spec, const voxel::Terrain& terrain) {
  try {
    voxel::plan_flyover(spec, terrain, nullptr);
  } catch (const voxel::Error& e) {
    return e.subject() + ": " + e.what();
  }
  return "no error";
}

class FlyoverScene : public ::testing::Test {
 protected:
  std::shared_ptr<voxel::Terrain> terrain = flyover_test::rough_terrain(256, 256, true);
};

}  // namespace

TEST_F(FlyoverScene, BadValuesAreNamedByPointerWithTheHttpDomains) {
  const std::vector<std::pair<json, std::string>> cases = {
      {{{"sea_level", 1e8}}, "/render/sea_level"},    {{{"sea_level", -2e6}}, "/render/sea_level"},
      {{{"sea_level", "high"}}, "/render/sea_level"}, {{{"water", "1E5082"}}, "/render/water"},
      {{{"water", {1, 2}}}, "/render/water"},         {{{"water", {0, 0, 256}}}, "/render/water/2"},
      {{{"water", {0, 0.5, 0}}}, "/render/water/1"},  {{{"curvature", "yes"}}, "/render/curvature"},
      {{{"curvature", 1}}, "/render/curvature"},      {{{"refraction", 1}}, "/render/refraction"},
      {{{"refraction", -1.5}}, "/render/refraction"}, {{{"refraction", "0.13"}}, "/render/refraction"},
      {{{"sea_levle", 10}}, "/render/sea_levle"},  // a typo is not ignored
  };
  for (const auto& [extra, pointer] : cases) {
    const std::string e = error_of(spec_with(extra), *terrain);
    EXPECT_EQ(e.substr(0, pointer.size() + 1), pointer + ":") << extra.dump() << " -> " << e;
  }
  // The domains' edges are accepted.
  for (const json& ok : {json{{"sea_level", -1e6}}, json{{"sea_level", 1e7}}, json{{"refraction", -1}},
                         json{{"curvature", true}}, json{{"curvature", "off"}}, json{{"water", {0, 255, 0}}}})
    EXPECT_EQ(error_of(spec_with(ok), *terrain), "no error") << ok.dump();
}

TEST_F(FlyoverScene, ThePlanCarriesTheSceneAndTheDatasetsEarthRadius) {
  const auto plain = voxel::plan_flyover(spec_with(json::object()), *terrain, nullptr);
  const voxel::Scene defaults;
  EXPECT_FALSE(plain.scene.sea_level);
  EXPECT_FALSE(plain.scene.curvature);
  EXPECT_EQ(plain.scene.refraction, defaults.refraction);
  EXPECT_EQ(plain.scene.earth_radius_m, defaults.earth_radius_m);  // no CRS: the mean radius

  const auto plan = voxel::plan_flyover(spec_with({{"sea_level", 300},
                                                   {"water", {255, 0, 255}},
                                                   {"curvature", "on"},
                                                   {"refraction", 0.25},
                                                   {"vertical_exaggeration", 2}}),
                                        *terrain, nullptr);
  ASSERT_TRUE(plan.scene.sea_level);
  EXPECT_EQ(*plan.scene.sea_level, 300);
  EXPECT_EQ(plan.scene.water, (voxel::Rgb{255, 0, 255}));
  EXPECT_EQ(plan.scene.curvature, std::optional<bool>(true));
  EXPECT_EQ(plan.scene.refraction, 0.25);
  EXPECT_EQ(plan.scene.vertical_exaggeration, 2);
  EXPECT_EQ(voxel::plan_flyover(spec_with({{"curvature", false}}), *terrain, nullptr).scene.curvature,
            std::optional<bool>(false));

  // With a georeference the radius is its ellipsoid's at the dataset's centre (here 60 N, WGS 84).
  const auto g = voxel::GeoRef::make("EPSG:32633", {350000, 30, 0, 6660000, 0, -30}, 256, 256);
  const auto geo = voxel::plan_flyover(spec_with(json::object()), *terrain, &g);
  EXPECT_EQ(geo.scene.earth_radius_m, g.earth_radius_m());
  EXPECT_NE(geo.scene.earth_radius_m, defaults.earth_radius_m);
}

TEST_F(FlyoverScene, FramesShowTheWaterAndTheirHashesChangeWithTheScene) {
  // A sea above every peak: every terrain pixel of the frame is water.
  const auto dry = voxel::plan_flyover(spec_with(json::object()), *terrain, nullptr);
  const auto wet = voxel::plan_flyover(spec_with({{"sea_level", 700}, {"water", {255, 0, 255}}}), *terrain, nullptr);
  const voxel::Image a = voxel::render_flyover_frame(dry, *terrain, 0).image;
  const voxel::Image b = voxel::render_flyover_frame(wet, *terrain, 0).image;
  const std::uint8_t* bottom = b.pixel(b.width / 2, b.height - 1);
  EXPECT_EQ(bottom[1], 0) << "no water at the bottom of the frame";
  EXPECT_EQ(bottom[0], bottom[2]);
  EXPECT_NE(a.rgb, b.rgb);
  // Each setting is in the frame hash (resume must not keep frames of another scene); the default
  // spelled out is the same frame.
  const std::string h0 = dry.frames[0].hash;
  for (const json& extra : {json{{"sea_level", 700}}, json{{"sea_level", 700}, {"water", {255, 0, 255}}},
                            json{{"curvature", "on"}}, json{{"curvature", "off"}}, json{{"refraction", 0.5}}})
    EXPECT_NE(voxel::plan_flyover(spec_with(extra), *terrain, nullptr).frames[0].hash, h0) << extra.dump();
  EXPECT_EQ(voxel::plan_flyover(spec_with({{"refraction", 0.13}, {"water", {30, 80, 130}}}), *terrain, nullptr)
                .frames[0]
                .hash,
            h0);
}
