#pragma once
// Building coarser levels in memory: each level halves both sides (rounding up); a sample of level
// k+1 is the mean of the (up to) 2x2 samples of level k that it covers (voxel/render/pyramid_rule.hpp,
// the rule ingest's pyramid shares).
#include <cstdint>
#include <string>
#include <vector>

#include "voxel/core/image.hpp"
#include "voxel/render/terrain.hpp"

namespace voxel {

Tile downsample_tile(const Tile& fine);

// FNV-1a over a tile's content, as hex; changes whenever any code or colour changes.
std::string content_hash(const Tile& tile);

}  // namespace voxel
