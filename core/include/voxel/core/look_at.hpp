#pragma once
// The heading and pitch of a camera looking from one point at another, in the camera contract's
// frame (docs/camera.md): x east, y south, z up, all in cells; heading clockwise from north (-y),
// pitch positive up. Used by `voxel render --look-at`, GET /v1/render look_at_* and flyover targets,
// so a look-at means the same everywhere.
#include <algorithm>
#include <cmath>

#include "voxel/core/angles.hpp"

namespace voxel {

struct LookAngles {
  double heading_deg = 0;  // [0, 360); 0 when the target is straight above or below
  double pitch_deg = 0;    // clamped to [-89, 89]: the contract's pitch domain is (-90, 90)
};

// dx, dy, dz: target minus camera, cells. A target at the camera itself gives heading 0, pitch 0.
inline LookAngles look_at_angles(double dx, double dy, double dz) {
  LookAngles a;
  const double horizontal = std::hypot(dx, dy);
  if (horizontal > 0) {
    a.heading_deg = degrees(std::atan2(dx, -dy));
    // A bearing a hair west of north is -tiny, and -tiny + 360 rounds to 360: that is north, 0.
    if (a.heading_deg < 0) a.heading_deg += 360;
    if (a.heading_deg >= 360) a.heading_deg = 0;
  }
  if (horizontal > 0 || dz != 0) a.pitch_deg = std::clamp(degrees(std::atan2(dz, horizontal)), -89.0, 89.0);
  return a;
}

}  // namespace voxel
