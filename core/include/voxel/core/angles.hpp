#pragma once
// Degrees <-> radians from std::numbers::pi, the project's one pi (camera angles are degrees at
// every interface, radians only inside the maths).
#include <numbers>

namespace voxel {

inline constexpr double radians(double degrees) { return degrees * (std::numbers::pi / 180); }
inline constexpr double degrees(double radians) { return radians * (180 / std::numbers::pi); }

}  // namespace voxel
