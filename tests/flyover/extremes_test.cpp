// The edges of each domain: huge and tiny numbers, poles and the antimeridian, one-pixel frames,
// very long paths. Each either works (finite cameras, a rendered frame) or is a named error.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include <GeographicLib/Geodesic.hpp>

#include "flyover_test_util.hpp"
#include "voxel/core/error.hpp"
#include "voxel/flyover/flyover.hpp"
#include "voxel/flyover/flyover_path.hpp"
#include "voxel/render/render.hpp"

using nlohmann::json;
using voxel::Vec3;

namespace {

json spec_between(double x0, double y0, double x1, double y1, double t1) {
  return {
      {"fps", 10},
      {"render", {{"width", 48}, {"height", 32}, {"quality", "fast"}, {"distance", 200}}},
      {"keyframes", json::array({{{"t", 0}, {"x", x0}, {"y", y0}, {"alt", 700}, {"heading", 0}, {"pitch", -20}},
                                 {{"t", t1}, {"x", x1}, {"y", y1}, {"alt", 700}, {"heading", 90}, {"pitch", -20}}})}};
}

std::string subject_of(const json& spec, const voxel::Terrain& terrain) {
  try {
    voxel::plan_flyover(spec, terrain, nullptr);
  } catch (const voxel::Error& e) {
    return e.subject();
  }
  return "(no error)";
}

class Extremes : public ::testing::Test {
 protected:
  std::shared_ptr<voxel::Terrain> terrain = flyover_test::rough_terrain(128, 128, true, 5);
};

}  // namespace

TEST_F(Extremes, HugeFpsOrFrameCountIsRefusedBeforeAllocatingFrames) {
  json s = spec_between(0, 0, 10, 0, 2);
  s["fps"] = 1e300;
  EXPECT_EQ(subject_of(s, *terrain), "/fps");
  s["fps"] = 5000;  // 10001 frames, one over the default limit
  EXPECT_EQ(subject_of(s, *terrain), "/fps");
  s.erase("fps");
  s["frame_count"] = 1e15;
  EXPECT_EQ(subject_of(s, *terrain), "/frame_count");
  s["frame_count"] = 2.5;
  EXPECT_EQ(subject_of(s, *terrain), "/frame_count");
}

TEST_F(Extremes, FarCoordinatesOnAPeriodicMapWrapAndRender) {
  const json s = spec_between(1e9, -1e9, 1e9 - 30, -1e9 + 40, 1);
  const auto plan = voxel::plan_flyover(s, *terrain, nullptr);
  ASSERT_EQ(plan.frames.size(), 11u);
  for (const auto& f : plan.frames) {
    EXPECT_TRUE(std::isfinite(f.camera.x) && std::isfinite(f.camera.y) && std::isfinite(f.camera.z));
    EXPECT_TRUE(std::isfinite(f.ground_m));
  }
  const auto out = voxel::render_flyover_frame(plan, *terrain, 5);
  EXPECT_EQ(out.image.width, 48);
  // The domain of x over HTTP and in `voxel render` too (the parameter table): |x| <= 2^40 cells.
  EXPECT_EQ(subject_of(spec_between(1099511627777.0, 0, 0, 0, 1), *terrain), "/keyframes/0/x");
}

TEST_F(Extremes, TinyAndHugeDurations) {
  auto plan = voxel::plan_flyover(spec_between(0, 0, 10, 0, 1e-6), *terrain, nullptr);
  EXPECT_EQ(plan.frames.size(), 1u);  // only t = 0 lies within a microsecond at 10 fps
  json s = spec_between(0, 0, 100, 0, 1e9);
  s["fps"] = 1e-6;
  plan = voxel::plan_flyover(s, *terrain, nullptr);
  EXPECT_EQ(plan.frames.size(), 1001u);
  EXPECT_NEAR(plan.frames.back().camera.x, 100, 1e-6);
}

TEST_F(Extremes, OnePixelFramesAndAltitudeLimits) {
  json s = spec_between(0, 0, 10, 0, 1);
  s["render"]["width"] = 1;
  s["render"]["height"] = 1;
  const auto plan = voxel::plan_flyover(s, *terrain, nullptr);
  EXPECT_EQ(voxel::render_flyover_frame(plan, *terrain, 0).image.rgb.size(), 3u);
  s["render"]["width"] = 0;
  EXPECT_EQ(subject_of(s, *terrain), "/render/width");
  s = spec_between(0, 0, 10, 0, 1);
  s["keyframes"][0]["alt"] = 1e7;
  EXPECT_NO_THROW(voxel::plan_flyover(s, *terrain, nullptr));
  s["keyframes"][0]["alt"] = 1e8;
  EXPECT_EQ(subject_of(s, *terrain), "/keyframes/0/alt");
  s = spec_between(0, 0, 10, 0, 1);
  s["keyframes"][1]["pitch"] = 89.999;
  EXPECT_NO_THROW(voxel::plan_flyover(s, *terrain, nullptr));
  s["keyframes"][1]["pitch"] = -90;
  EXPECT_EQ(subject_of(s, *terrain), "/keyframes/1/pitch");
}

TEST_F(Extremes, SpeedWithCoincidentKeyframesIsNamed) {
  json s = spec_between(5, 5, 5, 5, 1);
  s["speed"] = 10;
  for (auto& k : s["keyframes"]) k.erase("t");
  EXPECT_EQ(subject_of(s, *terrain), "/keyframes/1");
}

TEST(ExtremePaths, CatmullRomWithTimeGapsOfTwelveOrdersOfMagnitude) {
  voxel::CatmullRomPath path({0, 1e-6, 1e6, 1e6 + 1}, {{0, 0, 0}, {1, 0, 0}, {1000, 5, 3}, {1001, 5, 3}});
  for (double t : {0.0, 5e-7, 1e-6, 1.0, 5e5, 1e6, 1e6 + 0.5, 1e6 + 1}) {
    const Vec3 q = path.at(t), v = path.velocity(t);
    for (int c = 0; c < 3; ++c) ASSERT_TRUE(std::isfinite(q[c]) && std::isfinite(v[c])) << t;
  }
  EXPECT_NEAR(path.at(1e-6)[0], 1, 1e-9);
  EXPECT_NEAR(path.at(1e6)[0], 1000, 1e-9);
}

TEST(ExtremePaths, GeodesicOverThePoleAndAcrossTheAntimeridian) {
  const auto& g = GeographicLib::Geodesic::WGS84();
  voxel::GeodesicPath polar({0, 10}, {{89.9, 0, 0}, {89.9, 180, 0}});
  double s12, azi1, azi2;
  g.Inverse(89.9, 0, 89.9, 180, s12, azi1, azi2);
  for (double t : {0.0, 2.5, 5.0, 7.5, 10.0}) {
    double lat, lon, miss;
    g.Direct(89.9, 0, azi1, s12 * t / 10, lat, lon);
    const Vec3 q = polar.at(t);
    g.Inverse(lat, lon, q[0], q[1], miss);
    EXPECT_LT(miss, 1e-6) << t;
  }
  EXPECT_GT(polar.at(5)[0], 89.999);  // over the pole
  voxel::GeodesicPath dateline({0, 10}, {{60, 179, 0}, {60, -179, 0}});
  const Vec3 mid = dateline.at(5);
  EXPECT_NEAR(std::abs(mid[1]), 180, 1e-6);
  EXPECT_GT(mid[0], 60);  // a geodesic bows towards the pole
  EXPECT_NEAR(voxel::geodesic_distance_m(60, 179, 60, -179), 111.7e3, 1e3);
}

TEST_F(Extremes, VeryLongAglPathStaysSafeAndFast) {
  // 200 000 cells over a periodic map: 400 000 envelope samples.
  json s = spec_between(0, 0, 150000, 130000, 1000);
  for (auto& k : s["keyframes"]) {
    k["alt"] = 1;
    k["alt_ref"] = "agl";
  }
  s["fps"] = 0.5;
  s["clearance"] = {{"min_m", 30}, {"smoothing_m", 50}};
  const auto start = std::chrono::steady_clock::now();
  std::vector<double> times;
  for (int k = 0; k <= 20000; ++k) times.push_back(1000.0 * k / 20000);
  const auto samples = voxel::sample_flyover_path(s, *terrain, nullptr, times);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (const auto& f : samples)
    ASSERT_GE(f.camera.z, voxel::terrain_height_cells(*terrain, f.camera.x, f.camera.y) + 30 - 1e-9) << f.t;
  EXPECT_LT(seconds, 20.0);
}

TEST(ExtremeRanges, FrameNumbersBeyondIntAreRefused) {
  EXPECT_THROW(voxel::parse_frame_range("0-9999999999", 10), voxel::Error);
  EXPECT_THROW(voxel::parse_frame_range("4294967296", 10), voxel::Error);
  EXPECT_THROW(voxel::resolve_frame_range({-1, 3}, 10), voxel::Error);
  EXPECT_THROW(voxel::resolve_frame_range({0, 10}, 10), voxel::Error);
  EXPECT_EQ(voxel::resolve_frame_range({2, -1}, 10).last, 9);
}
