// Bad specs: each is a voxel::Error naming the field by its JSON pointer, thrown by plan_flyover
// (so before any frame renders).
#include <gtest/gtest.h>

#include <cmath>

#include "flyover_test_util.hpp"
#include "voxel/core/error.hpp"
#include "voxel/flyover/flyover.hpp"

using nlohmann::json;

namespace {

json minimal_spec() {
  return json::parse(R"({"fps": 10, "render": {"width": 320, "height": 200, "quality": "fast",
    "fov": 90, "distance": 800}, "keyframes": [{"t": 0, "x": 100, "y": 100, "alt": 200,
    "heading": 0, "pitch": 0}, {"t": 2, "x": 100, "y": -100, "alt": 200, "heading": 0, "pitch": 0}]})");
}

// The subject (JSON pointer) of the error plan_flyover throws; fails the test if none is thrown.
std::string error_subject(const json& spec, const voxel::Terrain& terrain, const voxel::FlyoverLimits& limits = {}) {
  try {
    voxel::plan_flyover(spec, terrain, nullptr, limits);
  } catch (const voxel::Error& e) {
    return e.subject();
  }
  ADD_FAILURE() << "no error for " << spec.dump();
  return "";
}

class SpecErrors : public ::testing::Test {
 protected:
  std::shared_ptr<voxel::Terrain> periodic = flyover_test::rough_terrain(256, 256, true);
  std::shared_ptr<voxel::Terrain> bounded = flyover_test::rough_terrain(256, 256, false);
};

}  // namespace

TEST_F(SpecErrors, TheIssuesSmallestSpecIsValid) {
  const auto plan = voxel::plan_flyover(minimal_spec(), *periodic, nullptr);
  EXPECT_EQ(plan.frames.size(), 21u);
}

TEST_F(SpecErrors, FewerThanTwoKeyframes) {
  json s = minimal_spec();
  s["keyframes"].erase(1);
  EXPECT_EQ(error_subject(s, *periodic), "/keyframes");
  s["keyframes"] = json::array();
  EXPECT_EQ(error_subject(s, *periodic), "/keyframes");
  s.erase("keyframes");
  EXPECT_EQ(error_subject(s, *periodic), "/keyframes");
}

TEST_F(SpecErrors, TimesNotIncreasing) {
  json s = minimal_spec();
  s["keyframes"].push_back({{"t", 2}, {"x", 0}, {"y", 0}, {"alt", 100}, {"heading", 0}, {"pitch", 0}});
  EXPECT_EQ(error_subject(s, *periodic), "/keyframes/2/t");
  s["keyframes"][2]["t"] = 1.5;
  EXPECT_EQ(error_subject(s, *periodic), "/keyframes/2/t");
  s = minimal_spec();
  s["keyframes"][0]["t"] = 1;  // frame k is at k / fps: the path starts at 0
  EXPECT_EQ(error_subject(s, *periodic), "/keyframes/0/t");
  s = minimal_spec();
  s["keyframes"][1].erase("t");
  EXPECT_EQ(error_subject(s, *periodic), "/keyframes/1/t");
}

// Issue 29: keyframes off a bounded map plan (as `voxel render` takes a camera there); the
// frames off it have no ground below (NaN) and the ones on it keep theirs.
TEST_F(SpecErrors, KeyframeOffANonPeriodicMapPlans) {
  json s = minimal_spec();  // y = -100 is off a bounded map
  const auto plan = voxel::plan_flyover(s, *bounded, nullptr);
  EXPECT_TRUE(std::isnan(plan.frames.back().ground_m)) << "the last frame is off the map";
  EXPECT_TRUE(std::isfinite(plan.frames.front().ground_m));
  s["keyframes"][0]["x"] = 256;  // the last cell is [255, 256): just off
  EXPECT_NO_THROW(voxel::plan_flyover(s, *bounded, nullptr));
  // the same keyframe on a periodic map wraps and is fine
  EXPECT_NO_THROW(voxel::plan_flyover(minimal_spec(), *periodic, nullptr));
}

TEST_F(SpecErrors, UnknownInterpolation) {
  json s = minimal_spec();
  s["interpolation"] = "cubic";
  EXPECT_EQ(error_subject(s, *periodic), "/interpolation");
  s["interpolation"] = 3;
  EXPECT_EQ(error_subject(s, *periodic), "/interpolation");
  s["interpolation"] = "geodesic";  // cell keyframes have no geodesic
  EXPECT_EQ(error_subject(s, *periodic), "/interpolation");
}

TEST_F(SpecErrors, FrameCountOverTheLimit) {
  voxel::FlyoverLimits limits;
  limits.max_frames = 20;  // the smallest spec has 21 frames
  EXPECT_EQ(error_subject(minimal_spec(), *periodic, limits), "/fps");
  json s = minimal_spec();
  s.erase("fps");
  s["frame_count"] = 21;
  EXPECT_EQ(error_subject(s, *periodic, limits), "/frame_count");
  s["frame_count"] = 20;
  EXPECT_NO_THROW(voxel::plan_flyover(s, *periodic, nullptr, limits));
  s["frame_count"] = 1;
  EXPECT_EQ(error_subject(s, *periodic), "/frame_count");
  s["fps"] = 10;  // both
  EXPECT_EQ(error_subject(s, *periodic), "/frame_count");
}

TEST_F(SpecErrors, SpecThatIsNotJson) {
  try {
    voxel::parse_flyover_json("{\"fps\": 10, \"keyframes\": [", "path.json");
    FAIL() << "no error";
  } catch (const voxel::Error& e) {
    EXPECT_EQ(e.subject(), "path.json");
    EXPECT_NE(std::string(e.what()).find("not JSON"), std::string::npos) << e.what();
  }
  EXPECT_EQ(error_subject(json::array({1, 2}), *periodic), "/");  // JSON, but not an object
}

TEST_F(SpecErrors, OtherFieldsAreNamedToo) {
  json s = minimal_spec();
  s["render"]["fov"] = 180;
  EXPECT_EQ(error_subject(s, *periodic), "/render/fov");
  s = minimal_spec();
  s["render"]["quality"] = "ultra";
  EXPECT_EQ(error_subject(s, *periodic), "/render/quality");
  s = minimal_spec();
  s["render"]["width"] = 5000;
  s["render"]["height"] = 5000;
  EXPECT_EQ(error_subject(s, *periodic), "/render/width");
  s = minimal_spec();
  s["keyframes"][1]["pitch"] = 90;
  EXPECT_EQ(error_subject(s, *periodic), "/keyframes/1/pitch");
  s = minimal_spec();
  s["keyframes"][1]["alt"] = "high";
  EXPECT_EQ(error_subject(s, *periodic), "/keyframes/1/alt");
  s = minimal_spec();
  s["keyframes"][0]["altitude"] = 3;  // a typo is not silently ignored
  EXPECT_EQ(error_subject(s, *periodic), "/keyframes/0/altitude");
  s = minimal_spec();
  s["keyframes"][1]["alt_ref"] = "sea";
  EXPECT_EQ(error_subject(s, *periodic), "/keyframes/1/alt_ref");
  s = minimal_spec();
  s["keyframes"][1].erase("heading");
  EXPECT_EQ(error_subject(s, *periodic), "/keyframes/1/heading");
  s = minimal_spec();
  s["heading"] = "target";
  EXPECT_EQ(error_subject(s, *periodic), "/target");
  s = minimal_spec();
  s["speed"] = 50;  // and every keyframe has t
  EXPECT_EQ(error_subject(s, *periodic), "/keyframes/0/t");
}

TEST_F(SpecErrors, GeographicKeyframesNeedAGeoreferencedTerrain) {
  json s = minimal_spec();
  s["keyframes"][0] = {{"t", 0}, {"lat", 78.1}, {"lon", 15.5}, {"alt", 500}, {"heading", 0}, {"pitch", 0}};
  EXPECT_EQ(error_subject(s, *periodic), "/keyframes/1");  // mixed with cells
  s["keyframes"][1] = {{"t", 2}, {"lat", 78.2}, {"lon", 15.5}, {"alt", 500}, {"heading", 0}, {"pitch", 0}};
  EXPECT_EQ(error_subject(s, *periodic), "/keyframes/0/lat");
  s["keyframes"][1]["lat"] = 91;
  EXPECT_EQ(error_subject(s, *periodic), "/keyframes/1/lat");
}
