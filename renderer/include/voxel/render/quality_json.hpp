#pragma once
// A Quality's knobs as JSON, one key per field of Quality under the field's own name; `sampling`
// is "nearest" or "bilinear". The bench suite writes it to results.json (docs/accuracy.md's preset
// table is made from it) and a flyover plan hashes it into every frame's id (docs/flyover.md), so
// a changed key or value re-renders resumed frames.
#include <nlohmann/json.hpp>

#include "voxel/render/quality.hpp"

namespace voxel {

nlohmann::json quality_json(const Quality& q);

}  // namespace voxel
