#pragma once
#include <string>

namespace voxel {
// Several lines: "voxel X.Y.Z (git REV)", then one "LIBRARY VERSION" line per library.
std::string version_text();
}  // namespace voxel
