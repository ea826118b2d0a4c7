// look_at_angles against values derived by hand (docs/camera.md's frame: x east, y south, z up;
// heading clockwise from north, -y; pitch positive up), never against the formula it uses.
#include <gtest/gtest.h>

#include "voxel/core/look_at.hpp"

namespace {

void expect_angles(double dx, double dy, double dz, double heading, double pitch) {
  const voxel::LookAngles a = voxel::look_at_angles(dx, dy, dz);
  EXPECT_NEAR(a.heading_deg, heading, 1e-12) << dx << ", " << dy << ", " << dz;
  EXPECT_NEAR(a.pitch_deg, pitch, 1e-12) << dx << ", " << dy << ", " << dz;
}

}  // namespace

TEST(LookAt, TheFourAxesAreTheFourCompassPoints) {
  expect_angles(0, -7, 0, 0, 0);   // north is -y
  expect_angles(3, 0, 0, 90, 0);   // east is +x
  expect_angles(0, 2, 0, 180, 0);  // south is +y
  expect_angles(-5, 0, 0, 270, 0);
}

TEST(LookAt, TheDiagonalsAreTheHalfWayBearings) {
  expect_angles(1, -1, 0, 45, 0);
  expect_angles(4, 4, 0, 135, 0);
  expect_angles(-2, 2, 0, 225, 0);
  expect_angles(-9, -9, 0, 315, 0);
  // A 3-4-5 triangle: east 3, north 4, so tan(heading) = 3/4; up 5 over a horizontal 5 is 45.
  expect_angles(3, -4, 5, 36.86989764584402, 45);
}

TEST(LookAt, PitchIsTheElevationAngle) {
  expect_angles(1, 0, 1, 90, 45);
  expect_angles(0, -1, -1, 0, -45);
  // Down sqrt(3) over a horizontal 1: tan = sqrt(3), 60 degrees.
  expect_angles(0, 1, -1.7320508075688772, 180, -60);
  // Down 100 over a horizontal 50 sqrt(2): tan = sqrt(2), the angle whose cosine is 1/sqrt(3).
  expect_angles(50, -50, -100, 45, -54.735610317245346);
}

TEST(LookAt, StraightDownAndUpClampToTheContractsPitchDomain) {
  expect_angles(0, 0, -10, 0, -89);  // heading 0 when the target is straight below
  expect_angles(0, 0, 3, 0, 89);
  expect_angles(1e-9, 0, -1e6, 90, -89);  // nearly straight down: clamped, heading still east
  expect_angles(0, 0, 0, 0, 0);           // the target is the camera
}

TEST(LookAt, HeadingWrapsIntoZeroTo360AcrossNorth) {
  // Just west of north: 360 - atan(1e-3) in degrees (atan(1e-3) = 1e-3 - 1e-9 / 3 + ... rad).
  const double just_west = 360 - (1e-3 - 1e-9 / 3 + 1e-15 / 5) * 180 / 3.14159265358979323846;
  expect_angles(-1e-3, -1, 0, just_west, 0);
  expect_angles(1e-3, -1, 0, 360 - just_west, 0);
  const voxel::LookAngles a = voxel::look_at_angles(-1e-300, -1, 0);
  EXPECT_GE(a.heading_deg, 0);
  EXPECT_LT(a.heading_deg, 360);
}
