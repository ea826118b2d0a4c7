// Orbit paths: the camera stays on the circle, turns at constant angular speed, looks at the
// centre, keeps its agl height and clearance, and bad orbits are errors naming their field.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "flyover_test_util.hpp"
#include "voxel/core/error.hpp"
#include "voxel/flyover/flyover.hpp"
#include "voxel/render/render.hpp"

using nlohmann::json;

namespace {

json orbit_spec(json path) {
  return {
      {"fps", 12}, {"render", {{"width", 64}, {"height", 40}, {"quality", "fast"}, {"distance", 300}}}, {"path", path}};
}

json msl_orbit() {
  return {{"type", "orbit"}, {"center", {{"x", 256}, {"y", 256}}},
          {"radius_m", 100}, {"alt", 900},
          {"start_deg", 90}, {"turns", 1.5},
          {"duration", 6}};
}

double angle_diff(double a, double b) {
  double d = std::fmod(a - b, 360.0);
  if (d > 180) d -= 360;
  if (d < -180) d += 360;
  return d;
}

}  // namespace

TEST(Orbit, CameraRunsTheCircleAtConstantAngularSpeedLookingAtTheCentre) {
  auto terrain = flyover_test::rough_terrain(512, 512, false);
  const auto plan = voxel::plan_flyover(orbit_spec(msl_orbit()), *terrain, nullptr);
  ASSERT_EQ(plan.frames.size(), 73u);  // 6 s at 12 fps, both ends
  EXPECT_DOUBLE_EQ(plan.duration, 6);
  const double zc = voxel::terrain_height_cells(*terrain, 256, 256);  // look-at: the ground at the centre
  for (const auto& f : plan.frames) {
    const double dx = f.camera.x - 256, dy = f.camera.y - 256;
    EXPECT_NEAR(std::hypot(dx, dy), 100, 1e-9) << f.index;  // cell_size_m 1: 100 m is 100 cells
    // Bearing from the centre: start 90 (east) + 1.5 turns * 360 * t / 6, clockwise from north (-y).
    const double bearing = std::atan2(dx, -dy) * 180 / std::numbers::pi;
    EXPECT_NEAR(angle_diff(bearing, 90 + 540 * f.t / 6), 0, 1e-9) << f.index;
    // It looks back at the centre: heading the bearing plus 180, pitch down the drop over 100 cells.
    EXPECT_NEAR(angle_diff(f.camera.heading_deg, 90 + 540 * f.t / 6 + 180), 0, 1e-6) << f.index;
    EXPECT_NEAR(f.camera.pitch_deg, std::atan((zc - f.camera.z) / 100) * 180 / std::numbers::pi, 1e-6) << f.index;
    EXPECT_NEAR(f.alt_m, 900, 1e-9);
  }
  EXPECT_NEAR(angle_diff(plan.frames.back().camera.heading_deg, plan.frames.front().camera.heading_deg), 180, 1e-6)
      << "1.5 turns end on the far side";
}

TEST(Orbit, AnAglOrbitStaysAboveTheGroundWithClearance) {
  auto terrain = flyover_test::rough_terrain(512, 512, false);
  json path = msl_orbit();
  path["alt"] = 40;
  path["alt_ref"] = "agl";
  path["turns"] = -1;  // anticlockwise
  json spec = orbit_spec(path);
  std::vector<double> times;
  for (int k = 0; k <= 4000; ++k) times.push_back(6.0 * k / 4000);
  const auto samples = voxel::sample_flyover_path(spec, *terrain, nullptr, times);
  const double clearance = voxel::metres_to_cells(terrain->info(), 10) - voxel::metres_to_cells(terrain->info(), 0);
  double worst = 1e300;
  for (const auto& f : samples) {
    const double ground = voxel::terrain_height_cells(*terrain, f.camera.x, f.camera.y);
    worst = std::min(worst, f.camera.z - ground - clearance);
  }
  EXPECT_GE(worst, -1e-9) << "below the ground plus the 10 m clearance";
  // Anticlockwise: the bearing decreases.
  const double b0 = std::atan2(samples[0].camera.x - 256, -(samples[0].camera.y - 256));
  const double b1 = std::atan2(samples[10].camera.x - 256, -(samples[10].camera.y - 256));
  EXPECT_LT(angle_diff(b1 * 180 / std::numbers::pi, b0 * 180 / std::numbers::pi), 0);
}

TEST(Orbit, BadOrbitsNameTheirField) {
  auto terrain = flyover_test::rough_terrain(512, 512, false);
  struct Case {
    const char* what;
    json spec;
    const char* pointer;
  };
  json off = msl_orbit();
  off["radius_m"] = 300;  // 256 + 300 leaves a 512-cell bounded map
  json zero = msl_orbit();
  zero["turns"] = 0;
  json type = msl_orbit();
  type["type"] = "spiral";
  json no_radius = msl_orbit();
  no_radius.erase("radius_m");
  json with_keys = orbit_spec(msl_orbit());
  with_keys["keyframes"] = json::array();
  json unknown = msl_orbit();
  unknown["radius"] = 5;
  const Case cases[] = {
      {"circle off the map", orbit_spec(off), "/path/radius_m"},
      {"zero turns", orbit_spec(zero), "/path/turns"},
      {"unknown type", orbit_spec(type), "/path/type"},
      {"missing radius", orbit_spec(no_radius), "/path/radius_m"},
      {"keyframes too", with_keys, "/keyframes"},
      {"unknown field", orbit_spec(unknown), "/path/radius"},
  };
  for (const auto& c : cases) {
    try {
      voxel::plan_flyover(c.spec, *terrain, nullptr);
      ADD_FAILURE() << c.what << ": accepted";
    } catch (const voxel::Error& e) {
      EXPECT_EQ(e.subject(), c.pointer) << c.what << ": " << e.what();
    }
  }
  // On a periodic map the same circle is fine (it wraps).
  auto periodic = flyover_test::rough_terrain(512, 512, true);
  EXPECT_NO_THROW(voxel::plan_flyover(orbit_spec(off), *periodic, nullptr));
}
