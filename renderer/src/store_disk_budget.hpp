#pragma once
// SlotFile's side of the fast stores' disk budget (set_store_disk_budget in tile_store.hpp).
#include <cstdint>
#include <string>

#include "voxel/render/tile_store.hpp"

namespace voxel {

// A level file's bytes on disk grew (or shrank) by `delta`.
void store_disk_change(std::int64_t delta);
// Whether `bytes` more fit the budget, and if so reserves them (the caller gives them back with
// store_disk_change(-bytes) once the write is counted); the first refusal is reported (on_full)
// naming `path`.
bool store_disk_room(std::uint64_t bytes, const std::string& path);

}  // namespace voxel
