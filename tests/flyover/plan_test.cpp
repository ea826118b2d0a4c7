// plan_flyover on cell paths: frame timing, camera rules (heading/pitch modes, speed), clearance
// over rough ground and over the real Comanche map, and the per-frame hashes resume relies on.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>

#include "flyover_test_util.hpp"
#include "voxel/core/error.hpp"
#include "voxel/flyover/flyover.hpp"
#include "voxel/render/render.hpp"

using nlohmann::json;

namespace {

json keyframe(double t, double x, double y, double alt) {
  return {{"t", t}, {"x", x}, {"y", y}, {"alt", alt}, {"heading", 0}, {"pitch", 0}};
}

json base_spec() {
  return {{"fps", 10},
          {"render", {{"width", 64}, {"height", 40}, {"quality", "fast"}, {"fov", 90}, {"distance", 300}}},
          {"keyframes", json::array({keyframe(0, 100, 100, 200), keyframe(2, 100, -100, 200)})}};
}

double angle_diff(double a, double b) {
  double d = std::fmod(a - b, 360.0);
  if (d > 180) d -= 360;
  if (d < -180) d += 360;
  return d;
}

// Camera altitude minus (bilinear ground + clearance), the worst over `n` times along the path.
double worst_margin(const json& spec, const voxel::Terrain& terrain, double clearance_cells, int n, double duration) {
  std::vector<double> times;
  for (int k = 0; k < n; ++k) times.push_back(duration * k / (n - 1));
  const auto samples = voxel::sample_flyover_path(spec, terrain, nullptr, times);
  double worst = 1e300;
  for (const auto& f : samples) {
    const double ground = voxel::terrain_height_cells(terrain, f.camera.x, f.camera.y);
    worst = std::min(worst, f.camera.z - (ground + clearance_cells));
  }
  return worst;
}

// Roughness: mean absolute second difference of a sequence.
double roughness(const std::vector<double>& v) {
  double sum = 0;
  for (std::size_t i = 1; i + 1 < v.size(); ++i) sum += std::abs(v[i + 1] - 2 * v[i] + v[i - 1]);
  return sum / double(v.size() - 2);
}

class Plan : public ::testing::Test {
 protected:
  std::shared_ptr<voxel::Terrain> terrain = flyover_test::rough_terrain(256, 256, true);
};

}  // namespace

TEST_F(Plan, FrameKIsAtTimeKOverFps) {
  const auto plan = voxel::plan_flyover(base_spec(), *terrain, nullptr);
  ASSERT_EQ(plan.frames.size(), 21u);
  EXPECT_DOUBLE_EQ(plan.fps, 10);
  EXPECT_DOUBLE_EQ(plan.duration, 2);
  for (const auto& f : plan.frames) EXPECT_DOUBLE_EQ(f.t, f.index / 10.0);
  // first and last frames sit on the keyframes (cell size 1 m: alt 200 m is 200 cells)
  EXPECT_NEAR(plan.frames.front().camera.x, 100, 1e-9);
  EXPECT_NEAR(plan.frames.front().camera.y, 100, 1e-9);
  EXPECT_NEAR(plan.frames.front().camera.z, 200, 1e-9);
  EXPECT_NEAR(plan.frames.back().camera.y, -100, 1e-9);
  EXPECT_EQ(plan.frames[3].camera.width, 64);
  EXPECT_EQ(plan.frames[3].camera.distance, 300);
  EXPECT_EQ(plan.quality.name, "fast");
}

TEST_F(Plan, FrameCountGivesFps) {
  json s = base_spec();
  s.erase("fps");
  s["frame_count"] = 7;
  const auto plan = voxel::plan_flyover(s, *terrain, nullptr);
  ASSERT_EQ(plan.frames.size(), 7u);
  EXPECT_DOUBLE_EQ(plan.fps, 3);
  EXPECT_NEAR(plan.frames.back().t, 2, 1e-12);
  EXPECT_NEAR(plan.frames.back().camera.y, -100, 1e-9);
}

TEST_F(Plan, SpeedGivesKeyframeTimes) {
  json s = base_spec();
  s["speed"] = 50;  // m/s; 200 cells of 1 m then 150
  for (auto& k : s["keyframes"]) k.erase("t");
  s["keyframes"].push_back({{"x", 250}, {"y", -100}, {"alt", 200}, {"heading", 0}, {"pitch", 0}});
  const auto plan = voxel::plan_flyover(s, *terrain, nullptr);
  ASSERT_EQ(plan.keyframe_times.size(), 3u);
  EXPECT_NEAR(plan.keyframe_times[1], 4, 1e-12);
  EXPECT_NEAR(plan.keyframe_times[2], 7, 1e-12);
  EXPECT_EQ(plan.frames.size(), 71u);
}

TEST_F(Plan, HeadingAlongThePathAndAtATarget) {
  json s = base_spec();
  s["heading"] = "path";  // flying -y is north: heading 0
  auto plan = voxel::plan_flyover(s, *terrain, nullptr);
  for (const auto& f : plan.frames) EXPECT_NEAR(angle_diff(f.camera.heading_deg, 0), 0, 1e-6) << f.index;
  s["keyframes"][1]["x"] = 300;
  s["keyframes"][1]["y"] = 100;  // now east: 90
  plan = voxel::plan_flyover(s, *terrain, nullptr);
  for (const auto& f : plan.frames) EXPECT_NEAR(f.camera.heading_deg, 90, 1e-6) << f.index;
  s["heading"] = {{"mode", "path"}, {"offset", -90}};
  plan = voxel::plan_flyover(s, *terrain, nullptr);
  EXPECT_NEAR(plan.frames[5].camera.heading_deg, 0, 1e-6);

  s = base_spec();
  s["heading"] = "target";
  s["pitch"] = "target";
  s["target"] = {{"x", 200}, {"y", 100}, {"alt", 100}};  // east of the start, 100 m lower
  plan = voxel::plan_flyover(s, *terrain, nullptr);
  EXPECT_NEAR(plan.frames[0].camera.heading_deg, 90, 1e-9);
  EXPECT_NEAR(plan.frames[0].camera.pitch_deg, -45, 1e-9);
  const auto& last = plan.frames.back().camera;  // at (100, -100): target is south-east
  EXPECT_NEAR(last.heading_deg, 180 - std::atan2(100, 200) * 180 / std::numbers::pi, 1e-9);
}

TEST_F(Plan, KeyframeHeadingsTurnTheShortWay) {
  json s = base_spec();
  s["keyframes"][0]["heading"] = 350;
  s["keyframes"][1]["heading"] = 10;
  const auto plan = voxel::plan_flyover(s, *terrain, nullptr);
  for (const auto& f : plan.frames) {
    const double h = f.camera.heading_deg;
    EXPECT_TRUE(h >= 350 - 1e-9 || h <= 10 + 1e-9) << f.index << " " << h;
  }
  EXPECT_NEAR(plan.frames[10].camera.heading_deg, 0, 1e-9);
}

TEST_F(Plan, FixedPitchAndPathPitch) {
  json s = base_spec();
  s["pitch"] = {{"mode", "fixed"}, {"deg", -20}};
  auto plan = voxel::plan_flyover(s, *terrain, nullptr);
  EXPECT_DOUBLE_EQ(plan.frames[4].camera.pitch_deg, -20);
  s["pitch"] = "path";
  s["interpolation"] = "linear";
  s["keyframes"][1]["alt"] = 400;  // climbs 200 over 200 cells: 45 degrees
  plan = voxel::plan_flyover(s, *terrain, nullptr);
  EXPECT_NEAR(plan.frames[4].camera.pitch_deg, 45, 1e-6);
}

TEST_F(Plan, AglPathNeverBelowGroundPlusClearanceOverRoughTerrain) {
  json s = base_spec();
  s["keyframes"] = json::array();
  const double pts[][2] = {{10, 10}, {240, 30}, {200, 250}, {30, 200}, {128, 128}, {500, -300}};
  for (int i = 0; i < 6; ++i)
    s["keyframes"].push_back({{"t", 4.0 * i},
                              {"x", pts[i][0]},
                              {"y", pts[i][1]},
                              {"alt", 2},
                              {"alt_ref", "agl"},
                              {"heading", 0},
                              {"pitch", 0}});
  s["clearance"] = {{"min_m", 15}, {"smoothing_m", 40}};
  // dense: 40000 samples over 20 s, about 0.05 cells apart; the rule must hold between frames too
  EXPECT_GE(worst_margin(s, *terrain, 15, 40000, 20), -1e-9);
  s["clearance"]["smoothing_m"] = 0;  // no smoothing: still safe
  EXPECT_GE(worst_margin(s, *terrain, 15, 40000, 20), -1e-9);
  s["interpolation"] = "linear";
  EXPECT_GE(worst_margin(s, *terrain, 15, 40000, 20), -1e-9);
}

TEST_F(Plan, MslPathWithClearanceIsLiftedOverTheGroundOnly) {
  json s = base_spec();
  s["keyframes"][0]["alt"] = 0;     // at sea level: under the ground everywhere
  s["keyframes"][1]["alt"] = 2000;  // far above everything at the end
  s["clearance"] = {{"min_m", 5}};
  EXPECT_GE(worst_margin(s, *terrain, 5, 20000, 2), -1e-9);
  const auto plan = voxel::plan_flyover(s, *terrain, nullptr);
  EXPECT_NEAR(plan.frames.back().camera.z, 2000, 1e-9);  // no lift where not needed
}

TEST_F(Plan, ClearanceSmoothingRemovesJitter) {
  json s = base_spec();
  s["fps"] = 50;
  s["keyframes"] = json::array({keyframe(0, 10, 128, 0), keyframe(10, 250, 128, 0)});
  for (auto& k : s["keyframes"]) k["alt_ref"] = "agl";
  auto altitudes = [&](double smoothing_m) {
    s["clearance"] = {{"min_m", 20}, {"smoothing_m", smoothing_m}};
    const auto plan = voxel::plan_flyover(s, *terrain, nullptr);
    std::vector<double> z, ground;
    for (const auto& f : plan.frames) {
      z.push_back(f.camera.z);
      ground.push_back(voxel::terrain_height_cells(*terrain, f.camera.x, f.camera.y));
    }
    return std::pair{roughness(z), roughness(ground)};
  };
  const auto [raw, ground] = altitudes(0);
  const auto [smooth, ground_again] = altitudes(30);
  const auto [smoother, ground_too] = altitudes(120);
  EXPECT_LT(smooth, 0.2 * ground) << smooth << " vs ground " << ground;
  EXPECT_LT(smooth, 0.5 * raw) << smooth << " vs unsmoothed " << raw;
  EXPECT_LT(smoother, 0.5 * smooth) << smoother << " vs " << smooth;
}

TEST_F(Plan, AglPathOverTheRealComancheMap) {
  if (!flyover_test::have_comanche()) GTEST_SKIP() << "Comanche maps not in " << flyover_test::comanche_dir();
  const auto c1w = flyover_test::comanche_c1w();
  json s = base_spec();
  s["keyframes"] = json::array();
  // a loop that leaves the map's first period (the map is periodic)
  const double pts[][2] = {{512, 512}, {900, 600}, {1300, 1100}, {700, 1400}, {300, 900}, {512, 512}};
  for (int i = 0; i < 6; ++i)
    s["keyframes"].push_back({{"t", 5.0 * i},
                              {"x", pts[i][0]},
                              {"y", pts[i][1]},
                              {"alt", 10},
                              {"alt_ref", "agl"},
                              {"heading", 0},
                              {"pitch", 0}});
  s["clearance"] = {{"min_m", 12}, {"smoothing_m", 60}};
  s["heading"] = "path";
  EXPECT_GE(worst_margin(s, *c1w, 12, 50000, 25), -1e-9);
}

TEST_F(Plan, FrameHashesIdentifyFrames) {
  json s = base_spec();
  s["interpolation"] = "linear";
  const auto a = voxel::plan_flyover(s, *terrain, nullptr);
  const auto b = voxel::plan_flyover(s, *terrain, nullptr);
  EXPECT_EQ(a.settings_hash, b.settings_hash);
  for (std::size_t k = 0; k < a.frames.size(); ++k) EXPECT_EQ(a.frames[k].hash, b.frames[k].hash);
  EXPECT_NE(a.frames[0].hash, a.frames[1].hash);
  // a longer linear path keeps its first frames: they may be reused on disk
  s["keyframes"].push_back(keyframe(3, 150, -100, 200));
  const auto longer = voxel::plan_flyover(s, *terrain, nullptr);
  EXPECT_NE(longer.settings_hash, a.settings_hash);
  for (std::size_t k = 0; k < a.frames.size(); ++k) EXPECT_EQ(longer.frames[k].hash, a.frames[k].hash) << k;
  // other render settings change every frame
  s = base_spec();
  s["interpolation"] = "linear";
  s["render"]["quality"] = "balanced";
  const auto other = voxel::plan_flyover(s, *terrain, nullptr);
  for (std::size_t k = 0; k < a.frames.size(); ++k) EXPECT_NE(other.frames[k].hash, a.frames[k].hash);
}

TEST(FrameRange, ParsesAndChecks) {
  auto r = voxel::parse_frame_range("3-7", 10);
  EXPECT_EQ(r.first, 3);
  EXPECT_EQ(r.last, 7);
  r = voxel::parse_frame_range("4", 10);
  EXPECT_EQ(r.first, 4);
  EXPECT_EQ(r.last, 4);
  r = voxel::parse_frame_range("8-", 10);
  EXPECT_EQ(r.last, 9);
  for (const char* bad : {"7-3", "0-10", "-3", "a-b", "", "1-2-3", "99999999999"}) {
    try {
      voxel::parse_frame_range(bad, 10);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const voxel::Error& e) {
      EXPECT_EQ(e.subject(), "frames") << bad;
    }
  }
  EXPECT_EQ(voxel::flyover_frame_name(0), "frame_00000.png");
  EXPECT_EQ(voxel::flyover_frame_name(123456), "frame_123456.png");
}

TEST(ExampleSpecs, CellExamplesPlanOnAPeriodicMap) {
  const auto terrain = flyover_test::rough_terrain(1024, 1024, true);
  for (const char* name : {"minimal.json", "comanche_loop.json"}) {
    const std::string path = std::string(VOXEL_SOURCE_DIR) + "/config/flyover/" + name;
    std::ifstream in(path);
    ASSERT_TRUE(in) << path;
    const json spec = voxel::parse_flyover_json(std::string(std::istreambuf_iterator<char>(in), {}), path);
    const auto plan = voxel::plan_flyover(spec, *terrain, nullptr);
    EXPECT_GT(plan.frames.size(), 10u) << name;
  }
}

TEST(AglAltitude, IsAboveTheGroundOnFlatTerrain) {
  // 50 m everywhere: agl 100 is 150 m; the clearance of 10 m does not lift it.
  const auto flat =
      voxel::make_memory_terrain(64, 64, std::vector<std::uint16_t>(64 * 64, 5000),
                                 std::vector<voxel::Rgb>(64 * 64, voxel::Rgb{90, 120, 60}), 0.01, 0, true, "flat");
  json s = base_spec();
  for (auto& k : s["keyframes"]) {
    k["alt"] = 100;
    k["alt_ref"] = "agl";
  }
  s["keyframes"][1]["alt"] = 300;  // climbs to 300 agl
  s["clearance"] = {{"min_m", 10}};
  const auto plan = voxel::plan_flyover(s, *flat, nullptr);
  EXPECT_NEAR(plan.frames.front().alt_m, 150, 1e-9);
  EXPECT_NEAR(plan.frames.back().alt_m, 350, 1e-9);
  EXPECT_NEAR(plan.frames.front().ground_m, 50, 1e-9);
}
