// The camera contract's derived quantities and its validation.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "voxel/core/error.hpp"
#include "voxel/render/camera.hpp"

using namespace voxel;

TEST(Camera, ViewFollowsTheContractFormulas) {
  Camera c{.heading_deg = 30, .pitch_deg = 10, .fov_deg = 60, .width = 800, .height = 600};
  View v(c);
  const double psi = 30 * std::numbers::pi / 180;
  EXPECT_NEAR(v.fx, std::sin(psi), 1e-15);
  EXPECT_NEAR(v.fy, -std::cos(psi), 1e-15);
  EXPECT_NEAR(v.rx, std::cos(psi), 1e-15);
  EXPECT_NEAR(v.ry, std::sin(psi), 1e-15);
  const double F = 400 / std::tan(30 * std::numbers::pi / 180);
  EXPECT_NEAR(v.focal, F, 1e-9);
  EXPECT_NEAR(v.horizon, 300 + F * std::tan(10 * std::numbers::pi / 180), 1e-9);
  EXPECT_NEAR(v.row_of(100, 50, 200), v.horizon - F * 50 / 200, 1e-9);
}

TEST(Camera, HeadingZeroLooksNorthAlongMinusY) {
  Camera c;
  View v(c);
  EXPECT_NEAR(v.fx, 0, 1e-15);
  EXPECT_NEAR(v.fy, -1, 1e-15);
  EXPECT_NEAR(v.rx, 1, 1e-15);  // right is east
}

TEST(Camera, HeadingsThatDifferByTurnsGiveIdenticalViews) {
  Camera a, b, c;
  a.heading_deg = 0;
  b.heading_deg = 360;
  c.heading_deg = -720;
  View va(a), vb(b), vc(c);
  EXPECT_EQ(va.fx, vb.fx);
  EXPECT_EQ(va.fy, vc.fy);
  EXPECT_EQ(va.rx, vc.rx);
}

TEST(Camera, WrapCoordinateIsExactForHugeValues) {
  EXPECT_EQ(wrap_coordinate(1e12, 1024), std::fmod(1e12, 1024));
  EXPECT_EQ(wrap_coordinate(1e15 + 3, 1024), std::fmod(1e15 + 3, 1024));
  EXPECT_EQ(wrap_coordinate(-1, 1024), 1023);
  double tiny = wrap_coordinate(-1e-300, 1024);
  EXPECT_GE(tiny, 0);
  EXPECT_LT(tiny, 1024);
}

namespace {
std::string error_subject(const Camera& c, const CameraLimits& limits = {}) {
  try {
    validate(c, limits);
  } catch (const Error& e) {
    return e.subject();
  }
  return "";
}
}  // namespace

TEST(Camera, ValidationNamesTheBadField) {
  Camera ok;
  EXPECT_EQ(error_subject(ok), "");
  auto with = [&](auto mutate) {
    Camera c = ok;
    mutate(c);
    return error_subject(c);
  };
  EXPECT_EQ(with([](Camera& c) { c.x = NAN; }), "camera.x");
  EXPECT_EQ(with([](Camera& c) { c.y = INFINITY; }), "camera.y");
  EXPECT_EQ(with([](Camera& c) { c.z = -INFINITY; }), "camera.z");
  EXPECT_EQ(with([](Camera& c) { c.heading_deg = NAN; }), "camera.heading_deg");
  EXPECT_EQ(with([](Camera& c) { c.pitch_deg = 90; }), "camera.pitch_deg");
  EXPECT_EQ(with([](Camera& c) { c.pitch_deg = -90; }), "camera.pitch_deg");
  EXPECT_EQ(with([](Camera& c) { c.fov_deg = 0; }), "camera.fov_deg");
  EXPECT_EQ(with([](Camera& c) { c.fov_deg = 180; }), "camera.fov_deg");
  EXPECT_EQ(with([](Camera& c) { c.distance = 0; }), "camera.distance");
  EXPECT_EQ(with([](Camera& c) { c.distance = 1e300; }), "camera.distance");
  EXPECT_EQ(with([](Camera& c) { c.width = 0; }), "camera.width");
  EXPECT_EQ(with([](Camera& c) { c.height = -5; }), "camera.height");
  EXPECT_EQ(with([](Camera& c) { c.width = 1 << 20; }), "camera.width");
  CameraLimits small;
  small.max_pixels = 100;
  Camera big = ok;
  big.width = 11;
  big.height = 10;
  EXPECT_EQ(error_subject(big, small), "camera.width");
  big.width = 10;
  EXPECT_EQ(error_subject(big, small), "");
}
